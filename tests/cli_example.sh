#!/bin/sh
# cli_example.sh: examples/bode_head.c, which make test builds against the
# build tree's libtfgen.so with the public headers alone, prints the gain and
# phase that tfgen --bode prints at the same frequencies.
. "$(dirname "$0")/clilib.sh"
example=${BUILD:-build}/bode_head

if "$example" >"$tmp/example.txt" 2>"$tmp/example.err" && [ ! -s "$tmp/example.err" ]; then
    ok "bode_head runs (exit 0, nothing on stderr)"
else
    notok "bode_head runs ($(head -n 1 "$tmp/example.err"))"
fi
rows=$(grep -vc '^#' "$tmp/example.txt")
check "bode_head prints 5 frequencies" [ "$rows" -eq 5 ]

# Each row against a one-point tfgen --bode at its frequency.  The example
# prints 9 decimals (half a unit: 5e-10) and evaluates by the Hessenberg
# solve where tfgen may use the factored form (the two agree to about 1e-12
# relative: 1e-11 dB), so 2e-9 dB and 2e-9 degrees is the tolerance.
grep -v '^#' "$tmp/example.txt" >"$tmp/rows.txt"
while read -r f mag phase; do
    "$TFGEN" --output head --fmin "$f" --fmax "$f" --points 1 --format tsv >"$tmp/one.tsv"
    if awk -F '\t' -v f="$f" -v mag="$mag" -v ph="$phase" '
        NR == 2 { dm = $2 - mag; dp = $3 - ph; if (dm < 0) dm = -dm; if (dp < 0) dp = -dp
                  found = ($1 == f + 0) && dm <= 2e-9 && dp <= 2e-9 }
        END { exit !found }' "$tmp/one.tsv"; then
        ok "bode_head at $f Hz: $mag dB, $phase deg as tfgen --bode"
    else
        notok "bode_head at $f Hz: $mag dB, $phase deg; tfgen --bode: $(sed -n 2p "$tmp/one.tsv")"
    fi
done <"$tmp/rows.txt"
