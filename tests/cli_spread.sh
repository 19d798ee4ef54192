#!/bin/sh
# cli_spread.sh: frequency responses of models whose parameters spread over
# many orders (masses 1e-3 to 1e3 kg, springs 1e-1 to 1e9 N/m, dampers 1e-4
# to 1e4 N s/m) from 1e-9 Hz to 1e15 Hz, against a 50-digit solve in
# absolute coordinates (tests/mp_drive.py), which shares no code with
# tfgen: whatever tfgen prints is within 1e-9 relative (1e-6 degrees), and
# a table the certified solve can give is not refused for the roots that
# only anchor its phase.
. "$(dirname "$0")/clilib.sh"

oracle=$(dirname "$0")/mp_drive.py
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the 50-digit comparisons"
    ok "skipped: no python3-mpmath"
    exit 0
fi

# Slow poles below the state matrix's rounding (|A| = 1.9e6 beside a
# 0.17 N/m spring and a 12448 N s/m damper): their refinement on
# s^2 M + s B + K fails, so the poles and zeros are refused.
cat >"$tmp/slow.model" <<'EOF2'
units si
mass m0 0.599852
mass m1 0.173729
mass m2 0.00678011
mass m3 158.26
mass m4 0.00109298
mass m5 1.03918
mass m6 245.351
mass m7 0.00305413
mass m8 2.11652
link g0 m0 ground 60694.7 0.000256423
link l1 m0 m1 2.9106e+08 1.68216
link l2 m1 m2 0.16612 11.5529
link l3 m2 m3 3.28325e+06 0.686512
link l4 m3 m4 1.28384e+08 0.0112099
link l5 m1 m5 6.1001e+07 5318.66
link l6 m2 m6 12.3888 12448.2
link l7 m6 m7 4.71091e+07 0.000353097
link l8 m4 m8 0.33929 0.0232988
link x0 m0 m2 0.215554 61.2355
force m0
output m0 m4 m8
EOF2

# compare LABEL EXACT TSV: every gain within 8.7e-9 dB (1e-9 relative) and
# every phase within 1e-6 degrees (modulo 360) of the oracle's.
compare() {
    awk -v label="$1" '
        function wrap(d) { d = d % 360; if (d > 180) d -= 360; if (d <= -180) d += 360; return d }
        function abs(x) { return x < 0 ? -x : x }
        FNR == NR { key = $1 " " sprintf("%.6e", $2); db[key] = $3; ph[key] = $4; next }
        FNR == 1 { for (i = 2; i <= NF; i += 2) { name[i] = $i; sub(/_mag_db$/, "", name[i]) } next }
        {
            f = sprintf("%.6e", $1)
            for (i = 2; i <= NF; i += 2) {
                key = name[i] " " f
                if (!(key in db)) { printf "%s: %s at %s Hz: no exact value\n", label, name[i], $1; bad++; continue }
                if (abs($i - db[key]) > 8.7e-9) { printf "%s: %s at %s Hz: %.12g dB, exact %.12g dB\n", label, name[i], $1, $i, db[key]; bad++ }
                if (abs(wrap($(i + 1) - ph[key])) > 1e-6) { printf "%s: %s at %s Hz: phase %.12g, exact %.12g\n", label, name[i], $1, $(i + 1), ph[key]; bad++ }
                rows++
            }
        }
        END { if (rows == 0) { printf "%s: no values\n", label; bad++ } exit bad > 0 }' "$2" "$3"
}

# spread_bode LABEL MODEL INPUT OUTPUTS Q: the Bode over 1e-9 Hz to 1e15 Hz
# (one point a decade) exits 0 and agrees with the oracle; the oracle's
# column stems are the output names with ':' as '_'.
spread_bode() {
    label=$1 model=$2 input=$3 outs=$4 q=$5
    iarg=""
    [ "$input" = "-" ] || iarg="--input $input"
    # shellcheck disable=SC2086
    if ! "$TFGEN" --model "$model" $iarg --output "$outs" --quantity "$q" --bode --fmin 1e-9 \
        --fmax 1e15 --points 25 --format tsv >"$tmp/$label.tsv" 2>"$tmp/$label.err"; then
        notok "$label: refused: $(cat "$tmp/$label.err")"
        return
    fi
    freqs=$(awk 'NR > 1 { printf "%s ", $1 }' "$tmp/$label.tsv")
    # shellcheck disable=SC2086
    python3 "$oracle" "$model" "$input" "$outs" "$q" $freqs | tr ':' '_' >"$tmp/$label.exact" &&
        compare "$label" "$tmp/$label.exact" "$tmp/$label.tsv"
    checked "$label: --bode $iarg --output $outs --quantity $q, 1e-9 Hz to 1e15 Hz, within 1e-9 of 50 digits"
}

"$TFGEN" --model "$tmp/slow.model" --poles >/dev/null 2>"$tmp/poles.err"
[ $? -eq 2 ] && grep -q 'could not be refined' "$tmp/poles.err"
checked "slow poles beyond their refinement: --poles refused"
spread_bode slow-force "$tmp/slow.model" - reaction,rel:m4:m0,link:l1,m8 disp
grep -q 'phase unwrapped from the lowest frequency' "$tmp/slow-force.err"
checked "slow-force: without the roots, the note says the phase is unwrapped along the grid"
spread_bode slow-ground "$tmp/slow.model" motion:ground m0,m8,rel:m8:ground,link:l8,reaction acc
spread_bode slow-held "$tmp/slow.model" motion:m1 m0,m8,rel:m0:m1,link:l1,reaction vel
