#!/bin/sh
# cli_psd_sparse.sh: --psd above 120 states (60 masses), where the spectra
# come from the sparse solve: a 64-mass chain against a 30-digit integration
# (tests/mp_psd.py), a 500-mass branched chain and a 70-mass motion of the
# frame against a trapezoidal quadrature of the Bode's values, and a far end
# below 1e-308.  The sparse and the dense path agree to 1e-9 on branched
# chains of 30 to 45 masses in tests/test_specsparse.c.
. "$(dirname "$0")/clilib.sh"
here=$(dirname "$0")

# rms_col FILE CHANNEL: the rms column of CHANNEL in an --evaluate tsv.
rms_col() {
    awk -F'\t' -v ch="$2" 'NR > 1 && $1 == ch { print $3 }' "$1"
}

# within GOT WANT TOL: |GOT - WANT| <= TOL |WANT|.
within() {
    awk -v g="$1" -v w="$2" -v t="$3" 'BEGIN { d = g - w; if (d < 0) d = -d; s = w < 0 ? -w : w; exit !(d <= t * s && s > 0) }'
}

# bode_rms BODE_TSV PSD: for each output of a Bode TSV (gain in dB), the
# r.m.s. of its response to the PSD by the trapezoidal rule in ln f over
# the Bode's grid, the PSD's log-log lines evaluated at each point.
bode_rms() {
    awk -F'\t' -v psdfile="$2" '
        FILENAME == psdfile {
            if ($1 ~ /^[0-9.eE+-]+$/ && $1 + 0 > 0) { np++; pf[np] = log($1); ps[np] = log($2) }
            next
        }
        FNR == 1 { for (c = 2; c <= NF; c += 2) { no++; col[no] = c; nm[no] = $c }; next }
        {
            u = log($1); s = 0
            for (i = 1; i < np; i++)
                if (u >= pf[i] && u <= pf[i + 1]) {
                    s = exp(ps[i] + (ps[i + 1] - ps[i]) * (u - pf[i]) / (pf[i + 1] - pf[i])); break
                }
            for (k = 1; k <= no; k++) {
                g = exp(log(10) * $(col[k]) / 10) * s * exp(u)
                if (nr > 0) tot[k] += 0.5 * (g + prev[k]) * (u - pu)
                prev[k] = g
            }
            pu = u; nr++
        }
        END { for (k = 1; k <= no; k++) { sub(/_mag_db$/, "", nm[k]); printf "%s %.12g\n", nm[k], sqrt(tot[k]) } }' \
        "$2" "$1"
}

# --- a 64-mass chain (128 states) against 30 digits ---------------------------
# chain_model 64 3170 23.9 1.i, its accelerations under data/floor-test.psd:
# python3 tests/mp_psd.py MODEL data/floor-test.psd acc m0 m32 m63 (37 s).
chain_model 64 3170 23.9 1.i >"$tmp/c64.model"
"$TFGEN" --model "$tmp/c64.model" --psd data/floor-test.psd --quantity acc --output m0,m32,m63 \
    --evaluate --format tsv >"$tmp/c64.tsv" 2>"$tmp/err"
check "64-mass chain --psd runs: $(head -c 200 "$tmp/err")" [ $? -eq 0 ]
bad=
for want in "m0 0.303156352200519" "m32 0.00970052727266715" "m63 0.00689401775055809"; do
    set -- $want
    got=$(rms_col "$tmp/c64.tsv" "$1")
    within "$got" "$2" 1e-9 || bad="$bad $1 $got (want $2)"
done
check "64-mass chain r.m.s. within 1e-9 of a 30-digit integration:$bad" [ -z "$bad" ]
"$TFGEN" --model "$tmp/c64.model" --psd data/floor-test.psd --points 3 >"$tmp/c64.txt" 2>&1
check "64-mass chain: the note names the sparse solve" \
    grep -q "^# responses from the sparse second-order solve (a model above 120 states), each certified to 1e-08 relative" "$tmp/c64.txt"

# --- a motion of the frame under a 70-mass branched chain ---------------------
# Its transmissibilities (the Bode's certified sparse values) integrated by
# the trapezoidal rule on 20000 log-spaced points: the rule's error, h^2
# (16 times smaller than on 5000 points), is below 1e-6 here.
if command -v python3 >/dev/null 2>&1; then
    python3 "$here/../bench/branched.py" 70 3 | sed 's/^force m0/motion ground/' >"$tmp/g70.model"
    "$TFGEN" --model "$tmp/g70.model" --psd data/floor-test.psd --weighting none --evaluate \
        --format tsv >"$tmp/g70.tsv" 2>"$tmp/err"
    check "70-mass motion of the frame --psd runs: $(head -c 200 "$tmp/err")" [ $? -eq 0 ]
    "$TFGEN" --model "$tmp/g70.model" --bode --quantity acc --fmin 0.5 --fmax 80 --points 20000 \
        --format tsv 2>/dev/null >"$tmp/g70.bode"
    bode_rms "$tmp/g70.bode" data/floor-test.psd >"$tmp/g70.want"
    bad=
    while read -r ch want; do
        got=$(rms_col "$tmp/g70.tsv" "$ch")
        within "$got" "$want" 1e-6 || bad="$bad $ch $got (want $want)"
    done <"$tmp/g70.want"
    [ -z "$bad" ] && [ -s "$tmp/g70.want" ]
    checked "70-mass motion: r.m.s. within 1e-6 of the Bode's quadrature:$bad"
    # The input channel: the PSD's own r.m.s., the closed-form integral of
    # its power laws, S_i f_i (r^(a+1) - 1)/(a + 1) a segment.
    want=$(awk '$1 ~ /^[0-9.eE+-]+$/ { n++; f[n] = $1; s[n] = $2 }
        END { for (i = 1; i < n; i++) { r = f[i + 1] / f[i]; a = log(s[i + 1] / s[i]) / log(r)
              ms += s[i] * f[i] * (exp((a + 1) * log(r)) - 1) / (a + 1) }
              printf "%.17g", sqrt(ms) }' data/floor-test.psd)
    got=$(rms_col "$tmp/g70.tsv" input)
    check "70-mass motion: the input's r.m.s. is the PSD's closed form $want ($got)" \
        within "$got" "$want" 1e-10
fi

# --- 500 masses (1000 states) ---------------------------------------------------
# The dense path took hours here.  Against the Bode's values on 20000
# points, the trapezoidal rule's error measured 1e-9 (m0) to 2.3e-6 (m499,
# whose peaks are narrowest), 16 times less than on 5000 points.  Valgrind
# would take an hour: under it the 70-mass runs above stand for it.
if command -v python3 >/dev/null 2>&1 && [ "${TFGEN_MEMCHECK:-0}" != 1 ]; then
    python3 "$here/../bench/branched.py" 500 1 >"$tmp/b500.model"
    start=$(date +%s)
    "$TFGEN" --model "$tmp/b500.model" --psd data/floor-test.psd --evaluate --format tsv \
        >"$tmp/b500.tsv" 2>"$tmp/err"
    check "500-mass --psd runs ($(($(date +%s) - start)) s): $(head -c 200 "$tmp/err")" [ $? -eq 0 ]
    "$TFGEN" --model "$tmp/b500.model" --bode --quantity acc --fmin 0.5 --fmax 80 --points 20000 \
        --format tsv 2>/dev/null >"$tmp/b500.bode"
    bode_rms "$tmp/b500.bode" data/floor-test.psd >"$tmp/b500.want"
    bad=
    while read -r ch want; do
        got=$(rms_col "$tmp/b500.tsv" "$ch")
        within "$got" "$want" 1e-5 || bad="$bad $ch $got (want $want)"
    done <"$tmp/b500.want"
    [ -z "$bad" ] && [ "$(wc -l <"$tmp/b500.want")" -eq 3 ]
    checked "500 masses: r.m.s. within 1e-5 of the Bode's quadrature:$bad"
fi

# --- a far end below 1e-308 ----------------------------------------------------
# A soft chain of 64 masses (k 1.07 N/m, c 0.0013 N s/m), the force at m0,
# a PSD up to 1000 Hz: each link passes about |k + jwc|/(m w^2), 1e-6 at
# 40 Hz, so m63's response is below 1e-308 from about 40 Hz.  Its cells are
# 0 there and said so; the r.m.s. comes from the resonances below 0.3 Hz.
chain_model 64 1.07 0.0013 1.i >"$tmp/soft.model"
printf '0.02 0.37\n1 0.37\n1000 0.0041\n' >"$tmp/soft.psd"
"$TFGEN" --model "$tmp/soft.model" --psd "$tmp/soft.psd" --output m0,m63 --quantity acc \
    --fmin 0.1 --fmax 1000 --points 4 >"$tmp/soft.txt" 2>"$tmp/err"
check "soft chain --psd runs: $(head -c 200 "$tmp/err")" [ $? -eq 0 ]
grep -q "^# m63: response below 1e-308 in the solve (beyond a double's digits) from [0-9.]* Hz, taken as 0 there" "$tmp/soft.txt" &&
    ! grep -q "^# m0: response below" "$tmp/soft.txt"
checked "soft chain: the far end's values below 1e-308 said so, the driving point's not"
"$TFGEN" --model "$tmp/soft.model" --psd "$tmp/soft.psd" --output m0,m63 --quantity acc \
    --fmin 0.1 --fmax 1000 --points 4 --format tsv >"$tmp/soft.tsv" 2>/dev/null
awk -F'\t' 'NR == 4 || NR == 5 { if ($3 != 0 || !($2 > 0)) bad = 1 } NR == 2 { if (!($3 > 0)) bad = 1 } END { exit bad || NR != 5 }' "$tmp/soft.tsv"
checked "soft chain: m63's PSD is 0 at 46 and 1000 Hz, m0's and m63's at 0.1 Hz are not"

# --- undamped: an infinite r.m.s. is refused ---------------------------------------
# Without dampers every mode's |H|^2 grows as 1/(f - f_n)^2, not
# integrable; the rule's nodes never land on f_n, and the dense path printed
# a finite r.m.s. (2587 m for the 30-mass chain).  Refused on both paths
# (64 masses: the sparse solve; 30: the dense LU), nothing written.
for nm in 64 30; do
    chain_model $nm 3170 0 1.i >"$tmp/und$nm.model"
    "$TFGEN" --model "$tmp/und$nm.model" --psd data/floor-test.psd --points 5 >"$tmp/out" 2>"$tmp/err"
    status=$?
    [ "$status" -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
        grep -q "^tfgen: an undamped mode at [0-9.]* Hz, inside the spectrum's 0.5 to 80 Hz: its response PSD is not integrable, the r.m.s. infinite (a damper in the mode's links makes it finite)\$" "$tmp/err"
    checked "undamped $nm-mass chain: --psd refused, the r.m.s. infinite: $(cat "$tmp/err")"
done
