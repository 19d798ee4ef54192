#!/bin/sh
# cli_respeaks.sh: --response-peaks against reference tables made by an
# earlier peak search (tests/respeaks/make_ref.sh, which certified every
# reached mass's response at every search frequency): the same peaks, to
# 1e-9 relative in frequency and magnitude, on the paper's models, the
# examples, motion inputs and random branched chains of 30 to 200 masses.
. "$(dirname "$0")/clilib.sh"

sh tests/respeaks/make_ref.sh "$TFGEN" "$tmp" 2>"$tmp/err"
check "the reference runs succeed: $(head -c 300 "$tmp/err")" [ $? -eq 0 ]
# One python3 for every table (its start-up is most of this test's time):
# a line "NAME ok" or "NAME why" per reference.
python3 - "$tmp" tests/respeaks/*.tsv >"$tmp/cmp" 2>&1 <<'PY'
import os, sys
def rows(path):
    lines = [l.rstrip('\n').split('\t') for l in open(path)]
    return lines[0], lines[1:]
def compare(ref, new):
    hr, want = rows(ref)
    hg, got = rows(new)
    if hr != hg or len(want) != len(got):
        return 'header or number of peaks differs: %d against %d' % (len(got), len(want))
    for r, g in zip(want, got):
        if r[:2] != g[:2]:
            return 'row %s became %s' % (r[:2], g[:2])
        for col in ('f_hz', 'mag'):
            i = hr.index(col)
            a, b = float(r[i]), float(g[i])
            if abs(a - b) > 1e-9 * abs(a):
                return '%s %s %s: want %s, got %s' % (r[0], r[1], col, r[i], g[i])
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
for ref in tests/respeaks/*.tsv; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done
exit 0
