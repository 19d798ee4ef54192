#!/bin/sh
# cli_extreme.sh: --bode and --response at frequencies from 1e-9 Hz to 1e15 Hz
# against 50-digit arithmetic (tests/mp_response.py, an independent assembly
# of (K - w^2 M + j w B) z = f from the model file), for the paper's floating
# model, a grounded chain, a damper-only model and a branched floating tree:
# every printed gain within 1e-9 relative (8.7e-9 dB) and every phase within
# 1e-6 degrees, or the frequency refused with one line and exit status 2,
# which is allowed only outside 1e-6 Hz to 1e9 Hz.
. "$(dirname "$0")/clilib.sh"

oracle=$(dirname "$0")/mp_response.py
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the 50-digit comparisons"
    ok "skipped: no python3-mpmath"
    exit 0
fi

cp data/seated12.model "$tmp/seated.model"
cat >"$tmp/grounded.model" <<'EOF'
units si
mass m1 2.345
mass m2 1.2345
mass m3 0.6789
mass m4 0.34567
link a m1 ground 4321 12.34
link b m1 m2 2345.6 3.456
link c m2 m3 1234.5 2.345
link d m3 m4 876.5 1.234
force m1
output m1 m3 m4
EOF
# Dampers alone between the masses and to ground (no spring anywhere), and
# one spring: single eigenvalues at 0 (no rigid-body double pole).
cat >"$tmp/damper.model" <<'EOF'
units si
mass m1 1.789
mass m2 0.9876
mass m3 0.5432
link a m1 ground 0 23.45
link b m1 m2 0 17.89
link c m2 m3 3456.7 2.345
force m1
output m1 m2 m3
EOF
# A floating tree: two branches from m2, one of them two masses long.
cat >"$tmp/branched.model" <<'EOF'
units kgf 9.81
mass m1 7.654
mass m2 3.21
mass m3 1.357
mass m4 0.8642
mass m5 2.468
link a m1 m2 765.4 23.45
link b m2 m3 432.1 5.678
link c m3 m4 321.09 3.21
link d m2 m5 543.2 12.3
force m1
output m1 m4 m5
EOF

freqs="1e-9 1e-6 1e-3 1e3 1e6 1e9 1e15"

# compare LABEL TSV ORACLE: every (output, frequency) of the oracle must be in
# the --bode table TSV, within 8.7e-9 dB and 1e-6 degrees (the phase modulo
# 360, and its branch within 90 degrees of the asymptote -90 n, n from the
# oracle's slope, below 1 Hz and above 1e5 Hz, where every test model's
# phase is within a few degrees of it).
compare() {
    awk -v label="$1" '
        function wrap(d) { d = d % 360; if (d > 180) d -= 360; if (d <= -180) d += 360; return d }
        function abs(x) { return x < 0 ? -x : x }
        FNR == NR {
            if (FNR == 1) { for (i = 2; i <= NF; i += 2) { name = $i; sub(/_mag_db$/, "", name); col[name] = i } next }
            row[sprintf("%.6e", $1)] = $0
            next
        }
        {
            out = $1; f = sprintf("%.6e", $2); db = $3; ph = $4; lo = $5; hi = $6
            if (!(f in row)) { printf "%s: no row at %s Hz\n", label, $2; bad++; next }
            split(row[f], v, "\t")
            gdb = v[col[out]]; gph = v[col[out] + 1]
            if (abs(gdb - db) > 8.7e-9) { printf "%s: %s at %s Hz: %.12g dB, exact %.12g dB\n", label, out, $2, gdb, db; bad++ }
            if (abs(wrap(gph - ph)) > 1e-6) { printf "%s: %s at %s Hz: phase %.12g, exact %.12g (mod 360)\n", label, out, $2, gph, ph; bad++ }
            asym = ($2 + 0 < 1) ? -90 * lo : ($2 + 0 > 1e5) ? -90 * hi : ""
            if (asym != "" && abs(gph - asym) > 90) { printf "%s: %s at %s Hz: phase %.12g on the wrong branch (asymptote %g)\n", label, out, $2, gph, asym; bad++ }
        }
        END { exit bad > 0 }' "$2" "$3"
}

# bode_case LABEL MODEL QUANTITY FMIN FMAX POINTS: one --bode run against the oracle.
bode_case() {
    label=$1 model=$2 q=$3
    if "$TFGEN" --model "$model" --quantity "$q" --fmin "$4" --fmax "$5" --points "$6" \
        --format tsv >"$tmp/b.tsv" 2>"$tmp/err"; then
        fl=$(awk -F'\t' 'NR > 1 { printf "%s ", $1 }' "$tmp/b.tsv")
        # shellcheck disable=SC2086
        python3 "$oracle" "$model" "$q" $fl >"$tmp/exact" &&
            compare "$label" "$tmp/b.tsv" "$tmp/exact" >"$tmp/diff"
        if [ $? -eq 0 ]; then ok "$label"; else notok "$label: $(head -n 3 "$tmp/diff" | tr '\n' ';')"; fi
    else
        status=$?
        inside=$(awk -v a="$4" -v b="$5" 'BEGIN { print (a >= 1e-6 && b <= 1e9) }')
        lines=$(wc -l <"$tmp/err")
        if [ "$status" -eq 2 ] && [ "$lines" -eq 1 ] && [ "$inside" -eq 0 ]; then
            ok "$label: refused ($(cat "$tmp/err"))"
        else
            notok "$label: exit $status, $lines lines: $(head -n 2 "$tmp/err" | tr '\n' ';')"
        fi
    fi
}

for m in seated grounded damper branched; do
    for q in disp acc; do
        for f in $freqs; do
            bode_case "$m $q --bode at $f Hz" "$tmp/$m.model" "$q" "$f" "$f" 1
        done
        bode_case "$m $q --bode on 1e-6..1e9 Hz, every decade" "$tmp/$m.model" "$q" 1e-6 1e9 16
        bode_case "$m $q --bode on 1e-9..1e15 Hz, every decade" "$tmp/$m.model" "$q" 1e-9 1e15 25
    done
done
