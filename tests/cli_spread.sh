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

# poles_within MODEL TSV TOL [COUNT]: tfgen's --poles table TSV against
# MODEL's 60-digit eigenvalues (tests/mp_poles.py), each pole against its
# nearest, within TOL of its modulus (tfgen's exact 0 is the oracle's
# rounding there); with COUNT, exactly that many poles.
poles_within() {
    MPDPS=60 python3 "$(dirname "$0")/mp_poles.py" "$1" >"$tmp/poles.exact" &&
        python3 - "$2" "$tmp/poles.exact" "$3" "${4:-0}" <<'PY'
import sys
got = [complex(float(r.split("\t")[0]), float(r.split("\t")[1]))
       for r in open(sys.argv[1]).read().split("\n")[1:] if r]
exact = [complex(*map(float, l.split())) for l in open(sys.argv[2]) if l.strip()]
tol, count = float(sys.argv[3]), int(sys.argv[4])
assert got and len(got) == len(exact) and count in (0, len(got)), (len(got), len(exact))
left = list(exact)
for p in got:
    q = min(left, key=lambda e: abs(e - p))
    left.remove(q)
    assert abs(q) < 1e-40 if p == 0 else abs(p - q) <= tol * abs(q), (p, q)
PY
}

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

# compare LABEL EXACT TSV [DB DEG]: every gain within DB dB (default 8.7e-9,
# 1e-9 relative) and every phase within DEG degrees (default 1e-6, modulo
# 360) of the oracle's.
compare() {
    awk -v label="$1" -v tdb="${4:-8.7e-9}" -v tdeg="${5:-1e-6}" '
        function wrap(d) { d = d % 360; if (d > 180) d -= 360; if (d <= -180) d += 360; return d }
        function abs(x) { return x < 0 ? -x : x }
        FNR == NR { key = $1 " " sprintf("%.6e", $2); db[key] = $3; ph[key] = $4; next }
        FNR == 1 { for (i = 2; i <= NF; i += 2) { name[i] = $i; sub(/_mag_db$/, "", name[i]) } next }
        {
            f = sprintf("%.6e", $1)
            for (i = 2; i <= NF; i += 2) {
                key = name[i] " " f
                if (!(key in db)) { printf "%s: %s at %s Hz: no exact value\n", label, name[i], $1; bad++; continue }
                if (abs($i - db[key]) > tdb) { printf "%s: %s at %s Hz: %.12g dB, exact %.12g dB\n", label, name[i], $1, $i, db[key]; bad++ }
                if (abs(wrap($(i + 1) - ph[key])) > tdeg) { printf "%s: %s at %s Hz: phase %.12g, exact %.12g\n", label, name[i], $1, $(i + 1), ph[key]; bad++ }
                rows++
            }
        }
        END { if (rows == 0) { printf "%s: no values\n", label; bad++ } exit bad > 0 }' "$2" "$3"
}

# spread_bode LABEL MODEL INPUT OUTPUTS Q [DB DEG]: the Bode over 1e-9 Hz to
# 1e15 Hz (one point a decade) exits 0 and agrees with the oracle (to DB dB
# and DEG degrees, as compare); the oracle's column stems are the output
# names with ':' as '_'.
spread_bode() {
    label=$1 model=$2 input=$3 outs=$4 q=$5 tdb=${6:-8.7e-9} tdeg=${7:-1e-6}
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
        compare "$label" "$tmp/$label.exact" "$tmp/$label.tsv" "$tdb" "$tdeg"
    checked "$label: --bode $iarg --output $outs --quantity $q, 1e-9 Hz to 1e15 Hz, within $tdb dB of 50 digits"
}

# Whether the refinement settles these poles is decided at the last bits
# (natively it does not; under valgrind's arithmetic it does): refused,
# or printed within the 1e-6 of their modulus the refinement's bound
# guarantees (zpk_refine.c, TRUST_REL), against 60-digit eigenvalues.
"$TFGEN" --model "$tmp/slow.model" --poles --format tsv >"$tmp/slow.tsv" 2>"$tmp/poles.err"
st=$?
if [ $st -eq 2 ]; then
    grep -q 'could not be refined' "$tmp/poles.err"
    checked "slow poles beyond their refinement: --poles refused"
else
    [ $st -eq 0 ] && poles_within "$tmp/slow.model" "$tmp/slow.tsv" 1e-6
    checked "slow poles at their refinement's edge: --poles printed within its bound of 1e-6"
fi
spread_bode slow-force "$tmp/slow.model" - reaction,rel:m4:m0,link:l1,m8 disp
# Whether those poles settle is again decided at the last bits (AVX-512's
# BLAS kernels settle them): without the roots the note says the phase is
# unwrapped along the grid; with them the factored form gave the phase,
# which the comparison above checked.
if grep -q 'no factored form' "$tmp/slow-force.err"; then
    grep -q 'phase unwrapped from the lowest frequency' "$tmp/slow-force.err"
    checked "slow-force: without the roots, the note says the phase is unwrapped along the grid"
else
    ! grep -q 'phase unwrapped from the lowest frequency' "$tmp/slow-force.err"
    checked "slow-force: with the roots refined, the phase is the factored form's"
fi
spread_bode slow-ground "$tmp/slow.model" motion:ground m0,m8,rel:m8:ground,link:l8,reaction acc
spread_bode slow-held "$tmp/slow.model" motion:m1 m0,m8,rel:m0:m1,link:l1,reaction vel

# A 21-mass branched chain the factored form fails its check on, so the
# sparse solve answers: at 1e8 Hz (m20 at -843 dB), factors in a pivot
# order chosen at 1e7 Hz leave refinement at a noise floor of 1.6e-9 and a
# printed gain 8.4e-10 relative off, inside the certificate.  Unsettled
# refinement on factors without a pivot search of their own is solved
# again with pivoting, and the table is within 2e-14 (asked: 1e-12,
# 8.7e-12 dB).
cat >"$tmp/kept.model" <<'EOF2'
units si
mass m0 0.517937
mass m1 2.28368
mass m2 350.965
mass m3 0.622158
mass m4 1.11442
mass m5 3.34433
mass m6 0.0128222
mass m7 1.17883
mass m8 6.01584
mass m9 57.2613
mass m10 0.00367063
mass m11 0.0661314
mass m12 0.00349964
mass m13 72.0887
mass m14 14.4754
mass m15 0.00178354
mass m16 781.917
mass m17 614.535
mass m18 8.38562
mass m19 4.93601
mass m20 0.00880977
link g0 m0 ground 0 19.2226
link g1 m6 ground 4.73385e+07 99.1245
link g2 m10 ground 701.201 26562.6
link l1 m0 m1 3144.16 421.207
link l2 m0 m2 298.24 32.5595
link l3 m2 m3 610810 0.142158
link l4 m1 m4 0.0212457 0
link l5 m4 m5 2.05315e+07 0.733053
link l6 m5 m6 0 186390
link l7 m3 m7 0 0.942419
link l8 m6 m8 3.66117e+06 0
link l9 m6 m9 0.0146772 1.2604
link l10 m8 m10 0 0.00102438
link l11 m7 m11 0.90045 39.1698
link l12 m10 m12 6.88804e+08 4957.01
link l13 m9 m13 0.191244 1.61271
link l14 m11 m14 3.21865e+07 560494
link l15 m14 m15 2.0788 0.876489
link l16 m15 m16 0.0290527 0.00290794
link l17 m16 m17 3.15927e+06 0.194784
link l18 m17 m18 0.0656283 0.0122274
link l19 m18 m19 41126.6 0.521243
link l20 m16 m20 1.43203e+07 0.00227709
link x0 m0 m5 9.83243e+07 15066.7
link x1 m0 m7 1.36041e+06 253541
link x2 m0 m13 43538.8 0
force m0
output m0 m10 m20
EOF2
spread_bode kept-order "$tmp/kept.model" - m0,m10,m20 acc 8.7e-12 1e-9

# A 14.5 kg body (m1, m3 joined by a 1.4e8 N/m spring) hung by a 0.023 N s/m
# damper from m0, which a 8440 N s/m damper holds: its pole -c/m =
# -1.58100e-3 came out of det(s^2 M + s B + K) = 0 as -1.58057e-3 (2.8e-4
# relative; its last digits move with the BLAS kernel), the root of Q as
# rounded, the soft damper lost in the stiff spring's entries.  Refused
# with the bound that says so; its Bode, by the
# sparse solve's link-wise residual, is right.
cat >"$tmp/rounded.model" <<'EOF2'
units si
mass m0 0.00976555
mass m1 13.7595
mass m2 6.45654
mass m3 0.749209
link g0 m0 ground 2.3777 8439.83
link l1 m0 m1 0 0.0229384
link l2 m0 m2 1.82205e+08 0
link l3 m1 m3 1.36913e+08 869.331
force m0
output m0 m2 m3
EOF2
for report in --poles --zpk; do
    "$TFGEN" --model "$tmp/rounded.model" $report >"$tmp/out" 2>"$tmp/err"
    [ $? -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
        grep -q 'pole -0.00158[0-9]*+0j is resolved only to [0-9.e+-]* relative by s^2 M + s B + K' \
            "$tmp/err"
    checked "a slow pole its Q's rounding leaves 2.8e-4 off: $report refused, with the bound"
done
spread_bode rounded "$tmp/rounded.model" - m0,m2,m3 acc
# Its response functions, by the sparse solve with every value certified
# (the Hessenberg solve gave the transmissibility to m3 9.5e-4 relative off
# at 1e-6 Hz), against the 50-digit definitions (tests/mp_response.py):
# each value within 1e-9 of its modulus.
"$TFGEN" --model "$tmp/rounded.model" --response apparent-mass,body-apparent-mass,transmissibility \
    --fmin 1e-9 --fmax 1e15 --points 9 --format tsv >"$tmp/resp.tsv" 2>"$tmp/resp.err" &&
    python3 "$(dirname "$0")/mp_response.py" "$tmp/rounded.model" response \
        $(awk 'NR > 1 { printf "%s ", $1 }' "$tmp/resp.tsv") >"$tmp/resp.exact" &&
    awk '
        function abs(x) { return x < 0 ? -x : x }
        FNR == NR { key = $1 " " sprintf("%.6e", $2); re[key] = $5; im[key] = $6; mag[key] = $3; next }
        FNR == 1 { for (i = 2; i <= NF; i++) col[i] = $i; next }
        {
            f = sprintf("%.6e", $1)
            for (i = 2; i <= NF; i++) {
                if (col[i] !~ /_re$/) continue
                name = col[i]; sub(/_re$/, "", name)
                key = name " " f
                if (!(key in re)) { printf "%s at %s Hz: no exact value\n", name, $1; bad++; continue }
                d = sqrt(($i - re[key]) ^ 2 + ($(i + 1) - im[key]) ^ 2) / mag[key]
                if (d > 1e-9) { printf "%s at %s Hz: %.17g %+.17gj, exact %s %+sj (%.2g)\n", name, $1, $i, $(i + 1), re[key], im[key], d; bad++ }
                cells++
            }
        }
        END { if (cells < 40) { printf "only %d values\n", cells; bad++ } exit bad > 0 }' \
        "$tmp/resp.exact" "$tmp/resp.tsv"
checked "rounded: --response from 1e-9 Hz to 1e15 Hz within 1e-9 of 50 digits"

# A 19-mass chain whose driving point's slow zeros are past their
# refinement (--zeros is refused) while its poles are resolved: --poles
# gives them, within 1e-10 of 60-digit eigenvalues (tests/mp_poles.py),
# the exact zeros at s = 0 exactly 0.
cat >"$tmp/zeros.model" <<'EOF2'
units si
mass m0 11.5546
mass m1 51.2234
mass m2 1.32677
mass m3 1.17206
mass m4 0.229725
mass m5 956.977
mass m6 0.0544741
mass m7 0.00775459
mass m8 0.0368529
mass m9 0.0365278
mass m10 0.0920878
mass m11 0.0405009
mass m12 0.00442449
mass m13 0.0897426
mass m14 0.0735174
mass m15 2.6028
mass m16 0.0162101
mass m17 0.00265905
mass m18 0.0164177
link g0 m0 ground 9265.49 0.768454
link g1 m3 ground 362.087 0.000985336
link l1 m0 m1 697.132 780049
link l2 m0 m2 5.14746e+06 346059
link l3 m2 m3 6.54963e+06 0
link l4 m0 m4 0 1131.35
link l5 m1 m5 9.22581e+07 87.363
link l6 m2 m6 114.759 91776.5
link l7 m6 m7 4.93991 0.000181478
link l8 m7 m8 271553 334.445
link l9 m5 m9 13.2065 1.08201
link l10 m6 m10 669.65 0.121093
link l11 m10 m11 2.00109 749.378
link l12 m11 m12 1237.89 4.86607
link l13 m12 m13 0 308.714
link l14 m12 m14 0.76301 0.0721782
link l15 m14 m15 1.70084 4.97379
link l16 m15 m16 521.567 0
link l17 m13 m17 67384.7 0.0790164
link l18 m17 m18 18401.2 77.3592
link x0 m0 m7 3986.32 0.000412513
link x1 m3 m7 1.47202 17.2678
link x2 m0 m5 7.00907e+06 10834.5
force m0
output m0 m9 m18
EOF2
"$TFGEN" --model "$tmp/zeros.model" --zeros >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q 'zeros near 0 below the rounding' "$tmp/err"
checked "slow zeros past their refinement: --zeros refused"
"$TFGEN" --model "$tmp/zeros.model" --poles --format tsv >"$tmp/poles.tsv" 2>"$tmp/err" &&
    poles_within "$tmp/zeros.model" "$tmp/poles.tsv" 1e-10 38
checked "its --poles printed all the same, within 1e-10 of 60 digits"
