#!/bin/sh
# make_ref.sh TFGEN [DIR]: writes the reference --peaks and --sweep tables
# (tsv, 17 digits) of tests/cli_drivepeaks.sh into DIR (default: this
# folder), every one over 0.01 to 10^4 rad/s, a decade beyond every chain's poles.  The
# tables were made with REF_OPTS="--points 4000" by the tfgen whose drive
# peak search put detail points around every pole and every zero of each
# output and steered its refinement by the dense model's Hessenberg slopes,
# on a grid eight times as dense as the default (at the default 500 points
# that search missed a shoulder's bump on 3 of the 18 tables, which a
# 4001-point Bode between the neighbouring peaks confirms);
# cli_drivepeaks.sh checks that any later search finds the same peaks on
# the default grid.  Run from the top of the source tree.
set -e
tfgen=${1:-./tfgen}
dir=${2:-tests/drivepeaks}
outs=m0,rel:m3:m20,link:l5,reaction
# run NAME N SEED INPUT [OPTION...]: the peaks of bench/branched.py N SEED
# with its force on m0 replaced by INPUT (ground: a moving frame; m10: a
# prescribed motion of m10; force: the force kept) into DIR/NAME.tsv, with
# REF_OPTS (unset in the test) after the options.
# With ONLY set (a list of names), the other tables are not made.
run() {
    name=$1 n=$2 s=$3 in=$4
    shift 4
    case " ${ONLY:-$name} " in *" $name "*) ;; *) return 0 ;; esac
    case $in in
    force) line="force m0" ;;
    *) line="motion $in" ;;
    esac
    python3 bench/branched.py $n $s | sed "s/^force m0/$line/" >$dir/tmp.model
    "$tfgen" --model $dir/tmp.model --peaks --fmin 0.0015915494309189535 \
        --fmax 1591.5494309189535 --format tsv $REF_OPTS "$@" >$dir/$name.tsv
}
# sweep NAME N SEED INPUT SPEC [OPTION...]: the --sweep SPEC of the same
# chain, as run() makes it, into DIR/NAME.tsv.
sweep() {
    name=$1 n=$2 s=$3 in=$4 spec=$5
    shift 5
    case " ${ONLY:-$name} " in *" $name "*) ;; *) return 0 ;; esac
    python3 bench/branched.py $n $s | sed "s/^force m0/motion $in/" >$dir/tmp.model
    "$tfgen" --model $dir/tmp.model --sweep "$spec" --fmin 0.0015915494309189535 \
        --fmax 1591.5494309189535 --format tsv $REF_OPTS "$@" >$dir/$name.tsv
}
# Random branched chains from 30 to 100 masses, all above the sparse
# search's threshold, on a moving frame and driven at m10, with the
# default outputs (masses) and with one output of every kind.
run g30-1 30 1 ground
run m30-2 30 2 m10
run g30-3-kinds 30 3 ground --output $outs
run g40-1 40 1 ground
run m40-3 40 3 m10
run m40-4-kinds 40 4 m10 --output $outs
run g60-2 60 2 ground
run m60-1 60 1 m10
run g60-5-kinds 60 5 ground --output $outs
run m60-6-kinds 60 6 m10 --output $outs
run g60-1-wk 60 1 ground --weighting wk
run m40-2-acc 40 2 m10 --quantity acc --output $outs
run g100-1 100 1 ground
run m100-2 100 2 m10
run g100-3-kinds 100 3 ground --output $outs
run m100-4-kinds 100 4 m10 --output $outs
# A force with relative motions and link forces: a drive too.
run f30-2-kinds 30 2 force --output rel:m3:m20,link:l5,m7,reaction
run f60-3-kinds 60 3 force --output rel:m3:m20,link:l5,m7,reaction
# Sweeps of a drive: a stiffness on a moving frame, a mass with outputs of
# every kind, a damping on a log scale through a weighting.
sweep s40-1 40 1 ground link.l5.k=200:800:3
sweep s40-4-kinds 40 4 m10 mass.m7=4:16:3 --output $outs
sweep s60-1-wk 60 1 ground link.l5.c=1:30:3:log --weighting wk
rm -f $dir/tmp.model
