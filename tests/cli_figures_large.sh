#!/bin/sh
# cli_figures_large.sh: --figures of large models (bench/branched.py N 1).
# From 25 masses the Bode figure's peaks come from the sparse search --peaks
# uses and its gain and phase from the certified sparse solve; beyond 120
# states (TF_COEFF_MAX_STATES) the typeset transfer functions are left out
# with a note, and no zero is computed.  The figure's data is checked
# against --bode --format tsv on its log-spaced points, an independent
# evaluation on another grid (every value certified by its error bound).
# Under valgrind (TFGEN_MEMCHECK=1) the smallest size that shows both, 61
# masses, stands in for 500, with short time responses.
. "$(dirname "$0")/clilib.sh"

if ! command -v python3 >/dev/null 2>&1; then
    ok "--figures of large models # skip python3 (bench/branched.py) not installed"
    exit 0
fi
here=$(dirname "$0")

# bode_agrees DIR MODEL: fig20_bode.dat against --bode --rad --format tsv on
# the figure's range and log-spaced points: gain within 1e-9 relative (1e-9
# dB below 1 dB), phase within 1e-6 degrees modulo 360 (both are unwrapped
# from the lowest frequency, on grids of different density), cells left
# empty below 1e-308 alike, and at least all but the two ends matched.
bode_agrees() {
    range=$(sed -n 's/^set xrange \[\(.*\):\(.*\)\]$/\1 \2/p' "$1/fig20_bode.gp")
    points=$(sed -n 's/^# [0-9]* frequencies (\([0-9]*\) log-spaced.*/\1/p' "$1/fig20_bode.dat")
    set -- "$1" "$2" $(echo "$range" | awk '{ pi = atan2(0, -1); printf "%.17g %.17g", $1 / (2 * pi), $2 / (2 * pi) }')
    "$TFGEN" --model "$2" --bode --rad --format tsv --fmin "$3" --fmax "$4" --points "$points" \
        >"$tmp/bode.tsv" 2>/dev/null || return 1
    awk -v want="$points" '
        FNR == 1 { file++ }
        file == 1 && !/^#/ { nf = split($0, a, " "); fig[sprintf("%.12e", $1)] = $0; next }
        file == 2 && FNR > 1 {
            split($0, b, "\t"); key = sprintf("%.12e", b[1])
            if (!(key in fig)) next
            split(fig[key], a, " "); m++
            for (i = 2; i <= nf; i++) {
                if (a[i] == "NaN" || b[i] == "") { if (a[i] != "NaN" || b[i] != "") bad = 1; continue }
                d = a[i] - b[i]
                if (i % 2 == 1) {
                    d -= 360 * int(d / 360); if (d > 180) d -= 360; if (d < -180) d += 360
                    if (d > 1e-6 || d < -1e-6) bad = 1
                } else {
                    s = b[i] < 0 ? -b[i] : b[i]; if (d < 0) d = -d
                    if (d > 1e-9 * (s > 1 ? s : 1)) bad = 1
                }
            }
        }
        END { exit bad || m < want - 2 }' "$1/fig20_bode.dat" "$tmp/bode.tsv"
}

if [ "${TFGEN_MEMCHECK:-0}" = 1 ]; then
    nm=61
    set -- --tmax 0.01
else
    nm=500
    set --
fi
python3 "$here/../bench/branched.py" "$nm" 1 >"$tmp/b.model"
timeout 120 "$TFGEN" --model "$tmp/b.model" --figures "$tmp/f" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 0 ] && grep -q "files written to $tmp/f/" "$tmp/stdout"; then
    ok "--figures of $nm masses completes (under timeout 120)"
else
    notok "--figures of $nm masses (status $status: $(head -c 300 "$tmp/stderr"))"
fi
note="tfgen: note: --figures: no typeset transfer functions: model '$tmp/b.model' has $nm masses, $((2 * nm)) states: the coefficient form is limited to 120 states"
if grep -qF "$note" "$tmp/stderr" && [ -z "$(ls "$tmp/f" | grep '_tf\.gp$')" ] &&
    grep -q "^# No typeset transfer functions (figNN_\*_tf.gp) were written: model .* has $nm masses" "$tmp/f/fig20_bode.gp"; then
    ok "$nm masses: no typeset transfer functions, said on stderr and in fig20_bode.gp"
else
    notok "$nm masses: transfer-function figures or their note ($(ls "$tmp/f" | tr '\n' ' '))"
fi
if grep -q "^# [0-9]* frequencies ([0-9]* log-spaced plus detail around the poles);" "$tmp/f/fig20_bode.dat" &&
    bode_agrees "$tmp/f" "$tmp/b.model"; then
    ok "$nm masses: the figure's gain and phase are --bode's on its log-spaced points"
else
    notok "$nm masses: fig20_bode.dat differs from --bode --format tsv"
fi
# The peaks drawn are --peaks' (the same sparse search, same range).
"$TFGEN" --model "$tmp/b.model" --peaks --format tsv 2>/dev/null |
    awk -F'\t' 'NR == 1 { for (c = 1; c <= NF; c++) if ($c == "w_rad_s") w = c; next } { print $1, $w }' |
    sort >"$tmp/peaks.want"
awk '!/^#/ { print $3, $1 }' "$tmp/f/fig20_peaks.dat" | sort >"$tmp/peaks.got"
if [ -s "$tmp/peaks.want" ] && cmp -s "$tmp/peaks.want" "$tmp/peaks.got"; then
    ok "$nm masses: fig20_peaks.dat holds --peaks' $(wc -l <"$tmp/peaks.got") peaks"
else
    notok "$nm masses: fig20_peaks.dat is not --peaks' peaks"
fi
if [ "${TFGEN_MEMCHECK:-0}" != 1 ] && grep -q "'m$((nm - 1))' is below 1e-308 m/N" "$tmp/stderr" &&
    grep -q NaN "$tmp/f/fig20_bode.dat"; then
    ok "$nm masses: the far end below 1e-308 is left out of the figure, with a note"
elif [ "${TFGEN_MEMCHECK:-0}" != 1 ]; then
    notok "$nm masses: the far end's empty cells or their note"
fi
if [ "${TFGEN_MEMCHECK:-0}" != 1 ] && command -v gnuplot >/dev/null 2>&1; then
    (cd "$tmp/f" && gnuplot fig20_bode.gp) >"$tmp/gp.out" 2>&1
    if [ $? -eq 0 ] && [ ! -s "$tmp/gp.out" ] && [ -s "$tmp/f/fig20_bode.png" ]; then
        ok "$nm masses: fig20_bode.gp renders silently"
    else
        notok "$nm masses: gnuplot fig20_bode.gp: $(head -c 300 "$tmp/gp.out")"
    fi
fi

# The same chain on a moving frame: a drive's figure leaves its far end
# below 1e-308 out too, and agrees with its --bode.
if [ "${TFGEN_MEMCHECK:-0}" != 1 ]; then
    sed 's/^force m0/motion ground/' "$tmp/b.model" >"$tmp/d.model"
    timeout 120 "$TFGEN" --model "$tmp/d.model" --figures "$tmp/fd" --tmax 0.01 \
        >"$tmp/stdout" 2>"$tmp/stderr"
    status=$?
    [ "$status" -eq 0 ] &&
        grep -q "'m$((nm - 1))' is below 1e-308 m per m/s^2 (-6150 dB), .*: the Bode figure leaves them out" "$tmp/stderr" &&
        grep -q NaN "$tmp/fd/fig20_bode.dat" && bode_agrees "$tmp/fd" "$tmp/d.model"
    checked "$nm masses on a moving frame: the figure leaves the far end below 1e-308 out, and is --bode's elsewhere"
fi

# 40 masses (80 states): the sparse path for the Bode figure, anchored on
# the roots' branch, and the typeset transfer functions still written.
python3 "$here/../bench/branched.py" 40 1 >"$tmp/b40.model"
"$TFGEN" --model "$tmp/b40.model" --figures "$tmp/f40" --tmax 0.01 >/dev/null 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 0 ] && [ "$(cd "$tmp/f40" && ls *_tf.gp | tr '\n' ' ')" = \
    "fig21_m0_tf.gp fig22_m20_tf.gp fig23_m39_tf.gp " ] && ! grep -q "No typeset" "$tmp/f40/fig20_bode.gp"; then
    ok "40 masses: the typeset transfer functions are written"
else
    notok "40 masses: figures (status $status: $(head -c 300 "$tmp/stderr"))"
fi
if bode_agrees "$tmp/f40" "$tmp/b40.model"; then
    ok "40 masses: the figure's gain and phase are --bode's on its log-spaced points"
else
    notok "40 masses: fig20_bode.dat differs from --bode --format tsv"
fi

# Within the limit, a coefficient beyond a double's range leaves just the
# typeset transfer functions out: 30 masses of 1 to 9 g on 10^12 N/m springs.
chain_model 30 1e12 50 grams "output m29" >"$tmp/stiff.model"
"$TFGEN" --model "$tmp/stiff.model" --figures "$tmp/fs" --tmax 0.01 >/dev/null 2>"$tmp/stderr"
status=$?
if [ "$status" -eq 0 ] && [ -s "$tmp/fs/fig20_bode.dat" ] && [ -z "$(ls "$tmp/fs" | grep '_tf\.gp$')" ] &&
    grep -q "^tfgen: note: --figures: no typeset transfer functions: the denominator: the coefficient of s^[0-9]* of a degree-60 polynomial is beyond the range of a double" "$tmp/stderr"; then
    ok "a coefficient beyond 1.8e308: the other figures written, the transfer functions left out with a note"
else
    notok "stiff model's figures (status $status: $(head -c 300 "$tmp/stderr"))"
fi
