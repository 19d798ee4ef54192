#!/bin/sh
# make_ref.sh TFGEN [DIR]: writes the reference --response-peaks tables (tsv,
# 17 digits) of tests/cli_respeaks.sh into DIR (default: this folder).  The tables were made
# by the tfgen whose peak search certified the responses of every reached
# mass at every search frequency; cli_respeaks.sh checks that any later
# search finds the same peaks.  Run from the top of the source tree.
set -e
tfgen=${1:-./tfgen}
dir=${2:-tests/respeaks}
all=apparent-mass,body-apparent-mass,impedance,transmissibility
motion=apparent-mass,impedance,transmissibility
for m in seated12 seated12-table1; do
    "$tfgen" --model data/$m.model --response-peaks $all --format tsv >$dir/$m.tsv
done
"$tfgen" --model examples/seat.model --response-peaks $all --format tsv >$dir/seat.tsv
"$tfgen" --model data/seat-cushion.model --response-peaks $motion --format tsv \
    >$dir/seat-cushion.tsv
"$tfgen" --model data/seated12-rigid-seat.model --output head,lumbar --response-peaks $motion \
    --format tsv >$dir/seated12-rigid-seat.tsv
# Random branched chains (bench/branched.py) on both sides of the sparse
# solve's threshold up to 200 masses, and one with every mass a
# transmissibility target.
for ns in 30:1 30:2 50:1 50:2 50:3 100:1 200:1; do
    n=${ns%:*}
    s=${ns#*:}
    python3 bench/branched.py $n $s >$dir/tmp.model
    "$tfgen" --model $dir/tmp.model --response-peaks $all --format tsv >$dir/b$n-$s.tsv
done
python3 bench/branched.py 40 4 >$dir/tmp.model
outs=$(awk '$1 == "mass" { printf "%s%s", s, $2; s = "," }' $dir/tmp.model)
"$tfgen" --model $dir/tmp.model --output "$outs" --response-peaks transmissibility --format tsv \
    >$dir/b40-4-all.tsv
# Motion inputs (the frame moves) of held bodies beyond the sparse solve's
# threshold, the far end and a middle mass as targets.
for ns in 40:1 100:2; do
    n=${ns%:*}
    s=${ns#*:}
    python3 bench/branched.py $n $s | sed 's/^force m0/motion ground/' >$dir/tmp.model
    "$tfgen" --model $dir/tmp.model --output m$((n - 1)),m$((n / 2)) --response-peaks $motion \
        --format tsv >$dir/m$n-$s.tsv
done
rm -f $dir/tmp.model
