#!/bin/sh
# mk_drive_sparse.sh: writes tests/drive_sparse.exact, the 50-digit values
# (tests/mp_drive.py, a dense solve in absolute coordinates) that
# tests/cli_drive_sparse.sh compares the drive's sparse Bode with: random
# branched chains (bench/branched.py) on a moving frame and driven at a
# middle mass.  Each line: CASE OUTPUT FREQ_HZ MAG_DB PHASE_DEG RE IM.
# Run from the source tree: sh tests/mk_drive_sparse.sh >tests/drive_sparse.exact
set -e
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
far="1e-9 1e-3 3 100"
near="1e-9 1e-3 3 100 1e3 1e9"
for n in 20 50 100 200; do
    python3 bench/branched.py $n 1 | sed 's/^force m0/motion ground/' >"$tmp/g$n"
    h=$((n / 2))
    l=$((n - 1))
    python3 tests/mp_drive.py "$tmp/g$n" - m$h,m$l,rel:m$l:m$h disp $far | sed "s/^/ground$n /"
    python3 tests/mp_drive.py "$tmp/g$n" - m0,rel:m1:m0,link:l1,reaction disp $near |
        sed "s/^/ground$n /"
done
for n in 20 50 100; do
    python3 bench/branched.py $n 2 | sed 's/^force m0/motion m10/' >"$tmp/m$n"
    l=$((n - 1))
    python3 tests/mp_drive.py "$tmp/m$n" - m$l disp $far | sed "s/^/mass$n /"
    python3 tests/mp_drive.py "$tmp/m$n" - m0,rel:m11:m10,rel:m0:ground,link:g,link:l1,reaction \
        disp $near | sed "s/^/mass$n /"
done
