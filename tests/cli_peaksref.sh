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
python3 tests/cmp_peaks.py "$tmp" value,output,peak f_hz,mag_db tests/peaksref/*.tsv >"$tmp/cmp" 2>&1
check "the comparison runs: $(tail -c 300 "$tmp/cmp" | tr "\n" " ")" [ $? -eq 0 ]
for ref in tests/peaksref/*.tsv; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done
exit 0
