#!/bin/sh
# cli_drivepeaks.sh: the --peaks of drives (random branched chains of 30 to
# 100 masses on a moving frame, driven at a mass, or under a force with
# relative and link outputs; outputs of every kind, an acceleration and an
# ISO weighting), and the --sweep of three of them, against reference
# tables made by an earlier search (tests/drivepeaks/make_ref.sh: detail
# around every pole and every zero, the Hessenberg slopes, a grid eight
# times as dense): the same peaks, to 1e-9 relative in frequency and
# magnitude.  Above all it checks the shoulders' bumps that the default
# grid's gains do not show.
. "$(dirname "$0")/clilib.sh"

if ! command -v python3 >/dev/null 2>&1; then
    ok "drive --peaks # skip python3 (bench/branched.py) not installed"
    exit 0
fi
# Under valgrind (tests/memcheck.sh) four tables of every kind of drive
# and option, and not the automatic ranges: the whole set takes minutes.
refs=tests/drivepeaks/*.tsv
if [ "${TFGEN_MEMCHECK:-0}" = 1 ]; then
    export ONLY="m30-2 g30-3-kinds m40-2-acc g60-1-wk"
    refs=$(for n in $ONLY; do echo "tests/drivepeaks/$n.tsv"; done)
fi
sh tests/drivepeaks/make_ref.sh "$TFGEN" "$tmp" 2>"$tmp/err"
check "the reference runs succeed: $(head -c 300 "$tmp/err")" [ $? -eq 0 ]
python3 tests/cmp_peaks.py "$tmp" value,output,peak f_hz,mag_db $refs >"$tmp/cmp" 2>&1
check "the comparison runs: $(tail -c 300 "$tmp/cmp" | tr "\n" " ")" [ $? -eq 0 ]
for ref in $refs; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done
# The automatic range of two chains whose poles lie between 0.1 and 1000
# rad/s is the tables' 0.01 to 10^4 rad/s: the same peaks without
# --fmin/--fmax.
mkdir "$tmp/auto"
autos="g100-1:100:1:ground m100-2:100:2:m10"
[ "${TFGEN_MEMCHECK:-0}" = 1 ] && autos=
for c in $autos; do
    name=${c%%:*}
    set -- $(echo "$c" | tr : ' ')
    python3 bench/branched.py "$2" "$3" | sed "s/^force m0/motion $4/" >"$tmp/auto.model"
    "$TFGEN" --model "$tmp/auto.model" --peaks --format tsv >"$tmp/auto/$name.tsv" 2>"$tmp/err"
    why=$(python3 tests/cmp_peaks.py "$tmp/auto" output f_hz,mag_db "tests/drivepeaks/$name.tsv" |
        cut -d' ' -f2-)
    check "$name over the automatic range: the same peaks: $why $(head -c 200 "$tmp/err")" \
        [ "$why" = ok ]
done
exit 0
