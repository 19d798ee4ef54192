#!/bin/sh
# cli_drivepeaks.sh: the --peaks of drives (random branched chains of 30 to
# 100 masses on a moving frame or driven at a mass, with outputs of every
# kind, an acceleration and an ISO weighting) against reference tables made
# by an earlier search (tests/drivepeaks/make_ref.sh, whose grid had detail
# around every pole and every zero): the same peaks, to 1e-9 relative in
# frequency and magnitude.
. "$(dirname "$0")/clilib.sh"

if ! command -v python3 >/dev/null 2>&1; then
    ok "drive --peaks # skip python3 (bench/branched.py) not installed"
    exit 0
fi
sh tests/drivepeaks/make_ref.sh "$TFGEN" "$tmp" 2>"$tmp/err"
check "the reference runs succeed: $(head -c 300 "$tmp/err")" [ $? -eq 0 ]
python3 tests/cmp_peaks.py "$tmp" output f_hz,mag_db tests/drivepeaks/*.tsv >"$tmp/cmp" 2>&1
check "the comparison runs: $(tail -c 300 "$tmp/cmp" | tr "\n" " ")" [ $? -eq 0 ]
for ref in tests/drivepeaks/*.tsv; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done
exit 0
