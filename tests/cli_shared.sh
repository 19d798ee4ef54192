#!/bin/sh
# cli_shared.sh: the sparse searches share their work between two threads
# as the threads come free (peaks.c, zpk_modal.c, response.c, sweep.c),
# each part on forgotten factors: their reports are the same, byte for
# byte, however the threads' timing falls, here with both threads on one
# core (taskset) against two; and a sweep's values, searched two at a
# time, are put together in order, the first failing value speaking.
. "$(dirname "$0")/clilib.sh"

if ! command -v python3 >/dev/null 2>&1; then
    ok "shared sparse searches # skip python3 not installed"
    exit 0
fi
python3 bench/branched.py 120 3 >"$tmp/b.model"

# same NAME ARGS...: the report of ARGS three times, once on one core.
same() {
    what=$1
    shift
    "$TFGEN" --model "$tmp/b.model" "$@" --format tsv >"$tmp/a.tsv" 2>"$tmp/e"
    check "$what runs: $(head -c 200 "$tmp/e")" [ $? -eq 0 ]
    "$TFGEN" --model "$tmp/b.model" "$@" --format tsv >"$tmp/b.tsv" 2>/dev/null
    if command -v taskset >/dev/null 2>&1 && taskset -c 0 true 2>/dev/null; then
        taskset -c 0 "$TFGEN" --model "$tmp/b.model" "$@" --format tsv >"$tmp/c.tsv" 2>/dev/null
    else
        cp "$tmp/b.tsv" "$tmp/c.tsv"
    fi
    check "$what: the same bytes three times, once on one core" \
        sh -c 'cmp -s "$1" "$2" && cmp -s "$1" "$3"' sh "$tmp/a.tsv" "$tmp/b.tsv" "$tmp/c.tsv"
    check "$what: with rows" [ "$(wc -l <"$tmp/a.tsv")" -gt 10 ]
}
same "--peaks of a 120-mass chain" --peaks
same "--response-peaks transmissibility" --response-peaks transmissibility --fmin 0.01 --fmax 1000
same "--sweep of three values" --sweep link.l5.k=1000:3000:3 --fmin 0.01 --fmax 1000

# Each value's rows are --peaks' of the model with that value, in order.
"$TFGEN" --model "$tmp/b.model" --sweep link.l5.k=1000:3000:3 --fmin 0.01 --fmax 1000 \
    --format tsv >"$tmp/sweep.tsv" 2>/dev/null
: >"$tmp/want"
for k in 1000 2000 3000; do
    "$TFGEN" --model "$tmp/b.model" --set link.l5.k=$k --peaks --fmin 0.01 --fmax 1000 \
        --format tsv 2>/dev/null | awk -F'\t' -v k=$k 'NR > 1 { print k, $1, $2, $3 }' >>"$tmp/want"
done
awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
             { print $c["value"], $c["output"], $c["f_hz"], $c["mag_db"] }' "$tmp/sweep.tsv" \
    >"$tmp/got"
check "the sweep's rows are --peaks' at each value, in order ($(wc -l <"$tmp/want") rows)" \
    cmp -s "$tmp/want" "$tmp/got"

# Values 1, 0 and -1 of a mass: the first that cannot be set speaks.
"$TFGEN" --model "$tmp/b.model" --sweep mass.m3=1:-1:3 --fmin 0.01 --fmax 1000 \
    >"$tmp/out" 2>"$tmp/e"
check "a sweep through a mass of 0 fails with status 2" [ $? -eq 2 ]
check "naming the first value that fails: $(cat "$tmp/e")" grep -q 'mass.m3 at 0:' "$tmp/e"
check "and writing nothing" [ ! -s "$tmp/out" ]
