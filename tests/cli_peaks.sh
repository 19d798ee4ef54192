#!/bin/sh
# cli_peaks.sh: --peaks and --paper-peaks through the binary: columns, and every
# peak against an independent search (the Bode table's gain on a dense grid
# around it), for the paper model and a user model, disp, vel and acc.
. "$(dirname "$0")/clilib.sh"

# A lightly damped chain (zeta about 1e-3) and a branched grounded model.
cat >"$tmp/chain.model" <<'EOF'
units si
mass m1 1.234
mass m2 0.8765
mass m3 0.4321
link a m1 ground 1500 0.0731
link b m1 m2 987.6 0.0412
link c m2 m3 654.3 0.0237
force m1
output m1 m2 m3
EOF

# dense_check LABEL MODEL-OPTION...: every --peaks row (of the outputs in
# $outs, or the model's) must be the maximum of
# the Bode gain on 2001 points within +-1e-4 of it (1e-7 apart): frequency to 1e-6
# relative, gain to 1e-6 dB.
dense_check() {
    label=$1
    shift
    if ! "$TFGEN" "$@" ${outs:+--output "$outs"} --peaks --format tsv >"$tmp/peaks.tsv" 2>"$tmp/err"; then
        notok "$label: --peaks failed: $(cat "$tmp/err")"
        return
    fi
    rows=$(awk 'NR > 1' "$tmp/peaks.tsv" | wc -l)
    bad=0
    awk -F'\t' 'NR > 1 { print $1, $2, $3 }' "$tmp/peaks.tsv" >"$tmp/rows"
    while read -r out f db; do
        lo=$(awk -v f="$f" 'BEGIN { printf "%.17g", f * 0.9999 }')
        hi=$(awk -v f="$f" 'BEGIN { printf "%.17g", f * 1.0001 }')
        "$TFGEN" "$@" --output "$out" --bode --fmin "$lo" --fmax "$hi" --points 2001 \
            --format tsv >"$tmp/bode.tsv" 2>/dev/null || { bad=1; continue; }
        awk -F'\t' -v f="$f" -v db="$db" '
            NR > 1 && (best == "" || $2 > best) { best = $2; fb = $1 }
            END {
                rf = (fb - f) / f; if (rf < 0) rf = -rf
                d = best - db; if (d < 0) d = -d
                exit !(rf < 1e-6 && d < 1e-6)
            }' "$tmp/bode.tsv" || bad=1
    done <"$tmp/rows"
    if [ "$bad" -eq 0 ] && [ "$rows" -ge 1 ]; then
        ok "$label: $rows peaks agree with a dense Bode search (1e-6 rel, 1e-6 dB)"
    else
        notok "$label: a peak disagrees with the dense Bode search ($(cat "$tmp/peaks.tsv"))"
    fi
}

for q in disp vel acc; do
    dense_check "paper model $q" --quantity "$q"
    dense_check "light chain $q" --model "$tmp/chain.model" --quantity "$q"
done
outs=seat,pelvis,head,lumbar,upperarm
dense_check "Table 1 seat mass, every mass" --set mass.seat=12 --quantity acc
outs=

# Columns, as DESIGN.md and the README give them.
if "$TFGEN" --peaks --format tsv | head -n 1 |
    grep -qx "$(printf 'output\tf_hz\tmag_db\tw_rad_s\tpole_re\tpole_im\tpole_fd_hz\tpole_zeta')"; then
    ok "--peaks columns"
else
    notok "--peaks columns: $("$TFGEN" --peaks --format tsv | head -n 1)"
fi
# The light chain has three peaks on m1, each beside its own mode.
if "$TFGEN" --model "$tmp/chain.model" --output m1 --peaks --format tsv | awk -F'\t' '
    NR > 1 { n++; r = ($4 - $6) / $6; if (r < 0) r = -r; if (r > 1e-4 || $8 > 2e-3) bad = 1 }
    END { exit !(n == 3 && !bad) }'; then
    ok "light chain: three peaks, each at its pole's damped frequency, zeta < 2e-3"
else
    notok "light chain peaks and poles"
fi
# A curve without a maximum in range says so; the displacement of the free
# body's head has none.
if "$TFGEN" --peaks --output head | grep -q "^# output 'head': no local maximum of the gain in range"; then
    ok "no peak in range: a note"
else
    notok "no peak in range note"
fi
# --fmin/--fmax bound the search: the seat's 5.44 Hz peak is outside 6-100 Hz.
[ "$("$TFGEN" --peaks --output seat --fmin 6 --fmax 100 --format tsv | wc -l)" -eq 1 ]
checked "--fmin/--fmax bound the peak search"
"$TFGEN" --peaks --points 1 >/dev/null 2>"$tmp/err"
if [ $? -eq 2 ] && grep -q "at least 2" "$tmp/err"; then
    ok "--peaks --points 1 is refused"
else
    notok "--peaks --points 1"
fi

# --- --paper-peaks ------------------------------------------------------------
"$TFGEN" --paper-peaks --format tsv >"$tmp/pp.tsv" 2>"$tmp/err"
[ $? -eq 0 ] && head -n 1 "$tmp/pp.tsv" | grep -qx "$(printf 'output\tsource\tf_hz\tmag_db\tw_rad_s\tmax_dev_db\tmax_dev_f_hz\tden_rhp_roots\tden_max_re')"
checked "--paper-peaks columns"
# The printed seat form's peaks: 50-digit values (see tests/test_printed.c).
if awk -F'\t' '
    $1 == "seat" && $2 == "printed" { n++; f[n] = $3; db[n] = $4; rhp = $8; re = $9 }
    $1 == "seat" && $2 == "model" { m = $3 }
    END {
        e1 = (f[1] - 5.53068622438515) / 5.53068622438515; if (e1 < 0) e1 = -e1
        e2 = (f[2] - 21.1756847514741) / 21.1756847514741; if (e2 < 0) e2 = -e2
        d = db[1] + 84.8804700903825; if (d < 0) d = -d
        exit !(n == 2 && e1 < 1e-9 && e2 < 1e-9 && d < 1e-9 && rhp == 2 && re > 5.5e-14 &&
               re < 5.6e-14 && (m - 5.443314395792) < 1e-9)
    }' "$tmp/pp.tsv"; then
    ok "--paper-peaks: printed seat peaks as a 50-digit evaluation, 2 RHP roots at +5.56e-14"
else
    notok "--paper-peaks values: $(cat "$tmp/pp.tsv")"
fi
if "$TFGEN" --paper-peaks | grep -q "output 'head' (Figure 22): printed denominator has 2 of 24 roots in the closed right half plane.*UNSTABLE"; then
    ok "--paper-peaks says the printed denominator is unstable"
else
    notok "--paper-peaks stability note"
fi
"$TFGEN" --paper-peaks --output pelvis >/dev/null 2>"$tmp/err"
if [ $? -eq 2 ] && grep -q "prints no transfer function" "$tmp/err"; then
    ok "--paper-peaks for an output the paper does not print is refused"
else
    notok "--paper-peaks --output pelvis"
fi
# An undamped mode beside damped ones: two equal masses on springs alone
# from a damped one, whose antisymmetric mode (8.94 rad/s) moves no
# damper.  Its infinite peak is left out with a note; the report keeps
# the finite peaks (it was refused), each at the 50-digit maximum.
printf 'units si\nmass c 1\nmass a 0.5\nmass b 0.5\nlink g c ground 100 2\nlink la c a 40 0\nlink lb c b 40 0\nforce a\noutput a b c\n' \
    >"$tmp/sym.model"
"$TFGEN" --model "$tmp/sym.model" --peaks >"$tmp/sym.txt" 2>"$tmp/err"
[ $? -eq 0 ] && [ "$(grep -c "peak left out, the first near 1.42712 Hz .*(an undamped mode)" \
    "$tmp/sym.txt")" -eq 2 ] && [ "$(grep -vc '^#' "$tmp/sym.txt")" -eq 6 ]
checked "an undamped mode's peak is left out with a note, the six finite peaks kept"
if python3 -c 'import mpmath' 2>/dev/null; then
    grep -v '^#' "$tmp/sym.txt" | awk '{ printf "%s %s ", $1, $2 }' >"$tmp/args"
    # shellcheck disable=SC2046
    python3 "$(dirname "$0")/mp_response.py" "$tmp/sym.model" disp --peak $(cat "$tmp/args") \
        >"$tmp/mp"
    awk '{ d = ($3 - $2) / $3; if (d < 0) d = -d; if (d > 1e-9) bad = 1 } END { exit bad || NR != 6 }' \
        "$tmp/mp"
    checked "and each at the oracle's maximum to 1e-9"
fi
