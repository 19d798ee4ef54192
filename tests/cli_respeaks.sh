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
python3 tests/cmp_peaks.py "$tmp" function,target f_hz,mag tests/respeaks/*.tsv >"$tmp/cmp" 2>&1
check "the comparison runs: $(tail -c 300 "$tmp/cmp" | tr "\n" " ")" [ $? -eq 0 ]
for ref in tests/respeaks/*.tsv; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done
exit 0
