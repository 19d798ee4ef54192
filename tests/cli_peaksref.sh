#!/bin/sh
# cli_peaksref.sh: --peaks, --sweep and an acceleration's peaks of random
# branched chains of 30 to 200 masses against reference tables made by an
# earlier sparse search (tests/peaksref/make_ref.sh, which certified every
# gain of a grid four times as dense around the poles): the same peaks, to
# 1e-9 relative in frequency and magnitude.  Above all it checks the
# shoulders' small bumps that the coarser grid sees only through its
# slopes.
. "$(dirname "$0")/clilib.sh"

sh tests/peaksref/make_ref.sh "$TFGEN" "$tmp" 2>"$tmp/err"
check "the reference runs succeed: $(head -c 300 "$tmp/err")" [ $? -eq 0 ]
python3 - "$tmp" tests/peaksref/*.tsv >"$tmp/cmp" 2>&1 <<'PY'
import os, sys
def rows(path):
    lines = [l.rstrip('\n').split('\t') for l in open(path)]
    return lines[0], lines[1:]
def compare(ref, new):
    hr, want = rows(ref)
    hg, got = rows(new)
    if hr != hg or len(want) != len(got):
        return 'header or number of peaks differs: %d against %d' % (len(got), len(want))
    num = [hr.index(c) for c in ('f_hz', 'mag_db')]
    keys = [i for i, c in enumerate(hr) if c in ('value', 'output', 'peak')]
    for r, g in zip(want, got):
        if [r[i] for i in keys] != [g[i] for i in keys]:
            return 'row %s became %s' % ([r[i] for i in keys], [g[i] for i in keys])
        for i in num:
            a, b = float(r[i]), float(g[i])
            if abs(a - b) > 1e-9 * abs(a):
                return '%s %s: want %s, got %s' % ([r[j] for j in keys], hr[i], r[i], g[i])
    return 'ok'
for ref in sys.argv[2:]:
    name = os.path.basename(ref)
    try:
        why = compare(ref, os.path.join(sys.argv[1], name))
    except (OSError, ValueError, IndexError) as e:
        why = str(e)
    print(name, why)
PY
check "the comparison runs: $(tail -c 300 "$tmp/cmp" | tr "\n" " ")" [ $? -eq 0 ]
for ref in tests/peaksref/*.tsv; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done
exit 0
