#!/bin/sh
# make_ref.sh TFGEN [DIR]: writes the reference --peaks and --sweep tables
# (tsv, 17 digits) of tests/cli_peaksref.sh into DIR (default: this
# folder).  The tables were made by the tfgen whose sparse peak search
# certified the gain at every frequency of a grid with 8 points a
# half-width over 8 half-widths around every pole; cli_peaksref.sh checks
# that any later search finds the same peaks.  Run from the top of the
# source tree.
set -e
tfgen=${1:-./tfgen}
dir=${2:-tests/peaksref}
# Random branched chains (bench/branched.py) from 30 to 200 masses, all
# above the sparse search's threshold, six seeds each.
for n in 30 60 100 200; do
    for s in 1 2 3 4 5 6; do
        python3 bench/branched.py $n $s >$dir/tmp.model
        "$tfgen" --model $dir/tmp.model --peaks --format tsv >$dir/b$n-$s.tsv
    done
done
python3 bench/branched.py 100 1 >$dir/tmp.model
"$tfgen" --model $dir/tmp.model --sweep link.l5.k=1000:3000:3 --fmin 0.01 --fmax 1000 \
    --format tsv >$dir/sweep-b100-1.tsv
"$tfgen" --model $dir/tmp.model --quantity acc --peaks --format tsv >$dir/b100-1-acc.tsv
rm -f $dir/tmp.model
