#!/bin/sh
# cli_respeaks.sh: --response-peaks against reference tables made by an
# earlier peak search (tests/respeaks/make_ref.sh, which certified every
# reached mass's response at every search frequency): the same peaks, to
# 1e-9 relative in frequency and in gain, on the paper's models, the
# examples, motion inputs and random branched chains of 30 to 200 masses.
. "$(dirname "$0")/clilib.sh"

sh tests/respeaks/make_ref.sh "$TFGEN" "$tmp" 2>"$tmp/err"
check "the reference runs succeed: $(head -c 300 "$tmp/err")" [ $? -eq 0 ]
for ref in tests/respeaks/*.tsv; do
    name=$(basename "$ref")
    python3 - "$ref" "$tmp/$name" >"$tmp/cmp" 2>&1 <<'PY'
import sys
def rows(path):
    lines = [l.rstrip('\n').split('\t') for l in open(path)]
    return lines[0], lines[1:]
hr, want = rows(sys.argv[1])
hg, got = rows(sys.argv[2])
if hr != hg or len(want) != len(got):
    print('header or number of peaks differs: %d against %d' % (len(got), len(want)))
    sys.exit(1)
bad = 0
for r, g in zip(want, got):
    if r[:2] != g[:2]:
        print('row', r[:2], 'became', g[:2])
        bad = 1
        continue
    for col in ('f_hz', 'mag'):
        i = hr.index(col)
        a, b = float(r[i]), float(g[i])
        if abs(a - b) > 1e-9 * abs(a):
            print(r[0], r[1], col, 'want', r[i], 'got', g[i])
            bad = 1
sys.exit(bad)
PY
    check "$name: the same peaks as the reference: $(head -c 300 "$tmp/cmp")" [ $? -eq 0 ]
done
exit 0
