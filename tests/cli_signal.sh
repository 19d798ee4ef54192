#!/bin/sh
# cli_signal.sh: end-to-end tests of --signal, --step, --psd, --weighting,
# --weighting-curve and --evaluate: bad files with FILE:LINE, the responses
# against independent exact computations (tests/mp_signal.py, 50 digits),
# closed forms, and the figures.
. "$(dirname "$0")/clilib.sh"
top=$PWD
oracle="python3 $top/tests/mp_signal.py"

# One mass on a spring and damper to ground, non-round values (3.05 Hz).
cat >"$tmp/one.model" <<'EOF'
units si
mass m 2.37
link s m ground 873.1 5.13
force m
output m
EOF

# --- bad files: FILE:LINE and exit status 2, nothing on stdout ---------------
bad() { # NAME OPTION CONTENT EXPECTED-MESSAGE
    printf '%b' "$3" >"$tmp/$1"
    (cd "$tmp" && "$TFGEN" --model one.model "$2" "$1" >out 2>err)
    status=$?
    if [ $status -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(cat "$tmp/err")" = "tfgen: $4" ]; then
        ok "$2 $1: $4"
    else
        notok "$2 $1: status $status, stderr: $(cat "$tmp/err")"
    fi
}
bad text.tsv --signal 't\tu\n0\t1\n0.1\tx\n' "text.tsv:3: value 'x' is not a number"
bad time.tsv --signal '0 1\nabc 2\n' "time.tsv:2: time 'abc' is not a number"
bad one.tsv --signal 't\tu\n0\t1\n' "one.tsv:2: only one sample; at least two are needed"
bad order.tsv --signal '0 1\n0.2 1\n0.1 2\n' \
    "order.tsv:3: time 0.10000000000000001 s is not after the previous 0.20000000000000001"
bad same.tsv --signal '0 1\n0.5 1\n0.5 2\n' "same.tsv:3: time 0.5 s is not after the previous 0.5"
bad nan.tsv --signal '0,1\n0.1,nan\n' "nan.tsv:2: value 'nan' is not finite"
bad inf.tsv --signal '0 1\n0.1 -inf\n' "inf.tsv:2: value '-inf' is not finite"
bad three.tsv --signal '0,1\n0.1,2,3\n' "three.tsv:2: expected 2 columns (time, value), found more"
bad zero.psd --psd 'f p\n1 0.1\n2 0\n' \
    "zero.psd:3: PSD 0 is not above 0 (points are joined on log-log axes; leave a band out instead of giving it 0)"
bad back.psd --psd 'f p\n1 0.1\n0.5 1\n' "back.psd:3: frequency 0.5 Hz is not after the previous 1"
bad neg.psd --psd '-1 0.1\n2 1\n' "neg.psd:1: frequency -1 Hz is not above 0"
bad short.psd --psd 'f p\n1 0.1\n' "short.psd:2: only one point; at least two are needed"
bad word.psd --psd 'f p\n1 0.1\n2 abc\n' "word.psd:3: PSD 'abc' is not a number"
# The streaming path (--evaluate alone) finds the same error at the same line.
(cd "$tmp" && "$TFGEN" --model one.model --signal text.tsv --evaluate >out 2>err)
[ $? -eq 2 ] && [ ! -s "$tmp/out" ] && grep -qx "tfgen: text.tsv:3: value 'x' is not a number" "$tmp/err" &&
    ok "--signal --evaluate streams: the same FILE:LINE message" ||
    notok "--signal --evaluate bad file: $(cat "$tmp/err")"
"$TFGEN" --signal "$tmp/none.tsv" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "cannot open '$tmp/none.tsv': No such file or directory" "$tmp/err" &&
    ok "--signal: a missing file" || notok "--signal missing file: $(cat "$tmp/err")"

# --- option errors -------------------------------------------------------------
opt_err() { # MESSAGE ARGS...
    want=$1
    shift
    "$TFGEN" "$@" >/dev/null 2>"$tmp/err"
    if [ $? -eq 2 ] && grep -qF -- "$want" "$tmp/err"; then ok "$*: refused"; else notok "$*: $(cat "$tmp/err")"; fi
}
opt_err "--evaluate: only with --signal or --psd, not with --bode" --evaluate
opt_err "--exposure: only with --evaluate" --signal data/floor-signal.tsv --exposure 4
opt_err "--axis-factor: expected a value > 0, got '0'" --signal data/floor-signal.tsv --evaluate --axis-factor 0
opt_err "--weighting: " --weighting Wx --bode
opt_err "--weighting: only with --bode, --peaks, --figures, --sweep, --impulse, --sine, --step, --signal or --psd, not with --modes" --modes --weighting Wk
opt_err "--evaluate: ISO 2631-1 weightings and evaluations are of acceleration" \
    --signal data/floor-signal.tsv --evaluate --quantity disp

# --- --signal against the exact first-order hold (50 digits) -----------------
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the 50-digit comparisons"
    ok "skipped: no python3-mpmath"
    mp=0
else
    mp=1
fi
# 240 samples in three step lengths (2, 1.3, 3.1 ms), time stamps of 4
# decimals (steps that differ in their last bits once read), a force with a
# component near the resonance.
python3 - "$tmp/sig.tsv" <<'EOF'
import math, sys
steps = [0.002, 0.0013, 0.0031]
t, rows = 0.0, ["time_s\tforce_n"]
for i in range(240):
    u = 37 * math.sin(2 * math.pi * 3.1 * t) + 11 * math.cos(2 * math.pi * 17 * t) + 5 * ((i * 7919) % 13 - 6)
    rows.append("%.4f\t%.9g" % (t, u))
    t += steps[i % 3]
open(sys.argv[1], "w").write("\n".join(rows) + "\n")
EOF
# within FILE COL_GOT COL_WANT TOL: the largest difference of two columns
# of a two-file join, relative to the largest |want|.
within() {
    awk -v tol="$4" -v g="$2" -v w="$3" '{ d = $g - $w; if (d < 0) d = -d; if (d > dm) dm = d
        a = $w < 0 ? -$w : $w; if (a > pk) pk = a } END { printf "%.3g", dm / pk; exit !(dm <= tol * pk) }' "$1"
}
if [ $mp -eq 1 ]; then
    $oracle foh 2.37 873.1 5.13 Wk "$tmp/sig.tsv" >"$tmp/foh.txt"
    "$TFGEN" --model "$tmp/one.model" --signal "$tmp/sig.tsv" --weighting Wk --format tsv |
        sed 1d | paste - "$tmp/foh.txt" | tr '\t' ' ' >"$tmp/j.txt"
    "$TFGEN" --model "$tmp/one.model" --signal "$tmp/sig.tsv" --quantity disp --format tsv |
        sed 1d | paste - "$tmp/foh.txt" | tr '\t' ' ' >"$tmp/jd.txt"
    [ "$(wc -l <"$tmp/j.txt")" -eq 240 ] && ok "--signal: one row per sample (240)" ||
        notok "--signal rows: $(wc -l <"$tmp/j.txt")"
    r=$(within "$tmp/j.txt" 2 6 1e-9) && ok "--signal acc against the exact FOH: $r of the peak" ||
        notok "--signal acc against the exact FOH: $r of the peak"
    r=$(within "$tmp/j.txt" 3 7 1e-9) && ok "--signal acc_w (Wk) against the exact FOH: $r of the peak" ||
        notok "--signal acc_w against the exact FOH: $r of the peak"
    r=$(within "$tmp/jd.txt" 2 4 1e-9) && ok "--signal disp against the exact FOH: $r of the peak" ||
        notok "--signal disp against the exact FOH: $r of the peak"
    r=$(within "$tmp/j.txt" 1 4 0) && ok "--signal: the signal's times, as read" || notok "--signal times"
fi
"$TFGEN" --model "$tmp/one.model" --signal "$tmp/sig.tsv" --weighting Wk --format tsv | head -n 1 >"$tmp/h"
[ "$(cat "$tmp/h")" = "$(printf 't_s\tm_acc\tm_acc_w')" ] && ok "--signal --weighting: columns t_s, m_acc, m_acc_w" ||
    notok "--signal columns: $(cat "$tmp/h")"

# --- --step: the closed form of one mass ---------------------------------------
"$TFGEN" --model "$tmp/one.model" --step --tmax 1.5 --dt 0.0025 --quantity disp --format tsv >"$tmp/step.tsv"
"$TFGEN" --model "$tmp/one.model" --step --tmax 1.5 --dt 0.0025 --quantity acc --format tsv >"$tmp/stepa.tsv"
python3 - "$tmp/step.tsv" "$tmp/stepa.tsv" <<'EOF' >"$tmp/step.out"
import math, sys
m, k, c = 2.37, 873.1, 5.13
wn = math.sqrt(k / m); z = c / (2 * math.sqrt(k * m)); wd = wn * math.sqrt(1 - z * z)
def x(t): return (1 - math.exp(-z * wn * t) * (math.cos(wd * t) + z * wn / wd * math.sin(wd * t))) / k
def a(t): return math.exp(-z * wn * t) * (math.cos(wd * t) - z * wn / wd * math.sin(wd * t)) / m
for path, f in ((sys.argv[1], x), (sys.argv[2], a)):
    rows = [l.split("\t") for l in open(path).read().split("\n")[1:] if l]
    pk = max(abs(f(float(r[0]))) for r in rows)
    d = max(abs(float(r[1]) - f(float(r[0]))) for r in rows)
    print(len(rows), "%.3g" % (d / pk), int(d <= 1e-9 * pk))
EOF
set -- $(sed -n 1p "$tmp/step.out")
[ "$1" = 601 ] && [ "$3" = 1 ] && ok "--step disp: 601 samples, closed form to $2 of the peak" ||
    notok "--step disp: $(cat "$tmp/step.out")"
set -- $(sed -n 2p "$tmp/step.out")
[ "$3" = 1 ] && ok "--step acc (1/m at t = 0+): closed form to $2 of the peak" ||
    notok "--step acc: $(cat "$tmp/step.out")"

# --- --sine and --impulse with --weighting: exact, through the step ----------
if [ $mp -eq 1 ]; then
    $oracle sine 2.37 873.1 5.13 Wk 7.3 4.1 0.5 0.0025 >"$tmp/sine.txt"
    "$TFGEN" --model "$tmp/one.model" --sine 7.3,4.1 --weighting Wk --tmax 0.5 --dt 0.0025 --format tsv |
        sed 1d | paste - "$tmp/sine.txt" | tr '\t' ' ' >"$tmp/j.txt"
    r=$(within "$tmp/j.txt" 2 6 1e-9) && r2=$(within "$tmp/j.txt" 3 7 1e-9) &&
        ok "--sine --weighting Wk: acc and acc_w as the 50-digit oscillator ($r, $r2 of the peaks)" ||
        notok "--sine --weighting: $r $r2"
    $oracle impulse 2.37 873.1 5.13 Wk 0.5 0.0025 >"$tmp/imp.txt"
    "$TFGEN" --model "$tmp/one.model" --impulse --weighting Wk --tmax 0.5 --dt 0.0025 --format tsv |
        sed 1d | paste - "$tmp/imp.txt" | tr '\t' ' ' >"$tmp/j.txt"
    r=$(within "$tmp/j.txt" 2 6 1e-9) && r2=$(within "$tmp/j.txt" 3 7 1e-9) &&
        ok "--impulse --weighting Wk: acc and acc_w as the 50-digit free response ($r, $r2 of the peaks)" ||
        notok "--impulse --weighting: $r $r2"
fi
# Their unweighted columns against the time-response engine of --sine and
# --impulse (rigid-body motion in closed form): the paper's floating body.
for rep in "--sine 15,5" --impulse; do
    "$TFGEN" $rep --quantity acc --output seat,head,lumbar --format tsv | sed 1d >"$tmp/u.tsv"
    "$TFGEN" $rep --weighting Wk --output seat,head,lumbar --format tsv | sed 1d >"$tmp/w.tsv"
    paste "$tmp/u.tsv" "$tmp/w.tsv" | tr '\t' ' ' >"$tmp/j.txt"
    r1=$(within "$tmp/j.txt" 6 2 1e-10) && r2=$(within "$tmp/j.txt" 8 3 1e-10) && r3=$(within "$tmp/j.txt" 10 4 1e-10) &&
        [ "$(wc -l <"$tmp/j.txt")" -eq 2001 ] &&
        ok "$rep --weighting: its unweighted columns are the $rep report's ($r1, $r2, $r3 of the peaks)" ||
        notok "$rep --weighting against $rep: $r1 $r2 $r3"
done
opt_err "--weighting: ISO 2631-1 weightings and evaluations are of acceleration" --sine 1 --weighting Wk --quantity all

# --- --psd: r.m.s. against an independent integration ---------------------------
if [ $mp -eq 1 ]; then
    set -- $($oracle psd 2.37 873.1 5.13 Wk data/floor-test.psd)
    "$TFGEN" --model "$tmp/one.model" --psd data/floor-test.psd --evaluate --format tsv >"$tmp/pe.tsv"
    awk -F'\t' -v r="$1" -v rw="$2" 'NR == 2 { d1 = ($3 - r) / r; d2 = ($4 - rw) / rw
        if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; printf "%.2g %.2g", d1, d2; exit !(d1 <= 1e-8 && d2 <= 1e-8) }' \
        "$tmp/pe.tsv" >"$tmp/d" && ok "--psd r.m.s. and Wk r.m.s. against mpmath quad: $(cat "$tmp/d")" ||
        notok "--psd r.m.s.: $(cat "$tmp/d") ($1 $2; $(sed -n 2p "$tmp/pe.tsv"))"
fi
# From a PSD only rms, rms_w, a8 and its ratios: the rest empty, null in json.
awk -F'\t' 'NR == 2 { exit !($5 == "" && $6 == "" && $7 == "" && $8 == "" && $10 == "" &&
    $13 == "" && $14 == "" && $9 != "" && $11 != "" && $12 != "") }' "$tmp/pe.tsv" &&
    ok "--psd --evaluate tsv: peak, crest, MTVV, VDV fields empty" || notok "--psd --evaluate fields: $(sed -n 2p "$tmp/pe.tsv")"
"$TFGEN" --model "$tmp/one.model" --psd data/floor-test.psd --evaluate --format json >"$tmp/pe.json"
grep -q '\["m", "Wk", [-0-9.e]*, [-0-9.e]*, null, null, null, null, [-0-9.e]*, null, [-0-9.e]*, [-0-9.e]*, null, null\]' "$tmp/pe.json" &&
    ok "--psd --evaluate json: null where a PSD leaves a value undefined" || notok "--psd json: $(grep '"m"' "$tmp/pe.json")"
# A constant PSD S0 from 1e-8 to 1e4 Hz through one mass: the mean square of
# the acceleration is S0/(2 pi m^2) (W - pi (c/2m - k/2c) + (c^2 - 2km)/(m^2 W)),
# W = 2 pi 1e4 (the tail beyond W and the band below 1e-8 Hz: < 1e-13).
printf 'f psd\n1e-8 0.0137\n1e4 0.0137\n' >"$tmp/flat.psd"
"$TFGEN" --model "$tmp/one.model" --psd "$tmp/flat.psd" --evaluate --weighting none --format tsv >"$tmp/flat.tsv"
awk -F'\t' 'NR == 2 { m = 2.37; k = 873.1; c = 5.13; s0 = 0.0137; pi = 3.14159265358979324; W = 2 * pi * 1e4
    ms = s0 / (2 * pi * m * m) * (W - pi * (c / (2 * m) - k / (2 * c)) + (c * c - 2 * k * m) / (m * m * W))
    d = ($3 - sqrt(ms)) / sqrt(ms); if (d < 0) d = -d; printf "%.2g", d; exit !(d <= 1e-8 && $3 == $4) }' \
    "$tmp/flat.tsv" >"$tmp/d" && ok "--psd constant spectrum, one mass: the closed-form integral to $(cat "$tmp/d")" ||
    notok "--psd constant spectrum: $(cat "$tmp/d"); $(sed -n 2p "$tmp/flat.tsv")"

# --- --evaluate: a sine of amplitude A over whole periods ------------------------
# The force that moves the mass as x = X (1 - cos w t) from rest gives the
# acceleration A cos w t, A = X w^2: r.m.s. A/sqrt2, peak A, VDV A (3T/8)^1/4.
# The force is sampled (linear between samples), which changes the response
# by about (w h)^2 / 8 = 3e-7 relative at 2.5 Hz and h = 0.1 ms: the tolerance.
python3 - "$tmp/cos.tsv" <<'EOF'
import math, sys
m, k, c, X, f = 2.37, 873.1, 5.13, 0.0123, 2.5
w = 2 * math.pi * f
rows = ["t\tu"]
for i in range(80001):  # 8 s: 20 whole periods
    t = i * 0.0001
    rows.append("%.4f\t%.17g" % (t, m * X * w * w * math.cos(w * t) + c * X * w * math.sin(w * t) + k * X * (1 - math.cos(w * t))))
open(sys.argv[1], "w").write("\n".join(rows) + "\n")
EOF
"$TFGEN" --model "$tmp/one.model" --signal "$tmp/cos.tsv" --evaluate --weighting none --format tsv >"$tmp/cos.out"
awk -F'\t' 'NR == 2 { A = 0.0123 * (2 * 3.14159265358979324 * 2.5) ^ 2; T = 8
    e1 = $3 / (A / sqrt(2)) - 1; e2 = $5 / A - 1; e3 = $8 / (A * (3 * T / 8) ^ 0.25) - 1; e4 = $7 / (A / sqrt(2)) - 1
    m = 0; if (e1 < 0) e1 = -e1; if (e2 < 0) e2 = -e2; if (e3 < 0) e3 = -e3; if (e4 < 0) e4 = -e4
    printf "%.2g %.2g %.2g %.2g", e1, e2, e3, e4; exit !(e1 < 1e-6 && e2 < 1e-6 && e3 < 1e-6 && e4 < 1e-6 && $3 == $4) }' \
    "$tmp/cos.out" >"$tmp/d" && ok "--evaluate, a cosine over whole periods: rms A/sqrt2, peak A, VDV A (3T/8)^1/4, MTVV (errors $(cat "$tmp/d"))" ||
    notok "--evaluate cosine: $(cat "$tmp/d"); $(sed -n 2p "$tmp/cos.out")"

# --- --evaluate on the shipped signal against an independent evaluation --------
# The evaluation's values from the --signal table (17 digits) by
# tests/mp_signal.py's own trapezoidal sums and 1 s windows.
"$TFGEN" --signal data/floor-signal.tsv --weighting Wk --format tsv >"$tmp/floor.tsv"
"$TFGEN" --signal data/floor-signal.tsv --evaluate --exposure 2.5 --axis-factor 1.4 --format tsv >"$tmp/ev.tsv"
python3 "$top/tests/mp_signal.py" metrics "$tmp/floor.tsv" 2.5 1.4 seat_acc seat_acc_w head_acc head_acc_w \
    lumbar_acc lumbar_acc_w >"$tmp/met.txt"
awk 'FNR == 1 { f++ } f == 1 { v[$1] = $0; next } FNR > 1 { split($0, e, "\t")
        split(v[e[1] "_acc"], r, " "); split(v[e[1] "_acc_w"], w, " ")
        # rms rms_w peak_w crest mtvv vdv a8 vdv8 and the four ratios
        want[3] = r[2]; want[4] = w[2]; want[5] = w[3]; want[6] = w[4]; want[7] = w[5]; want[8] = w[6]
        want[9] = w[7]; want[10] = w[8]; want[11] = w[7] / 0.5; want[12] = w[7] / 1.15
        want[13] = w[8] / 9.1; want[14] = w[8] / 21
        for (i = 3; i <= 14; i++) { d = (e[i] - want[i]) / want[i]; if (d < 0) d = -d; if (d > dm) dm = d }
        rows++ }
    END { printf "%.2g", dm; exit !(rows == 3 && dm <= 1e-9) }' "$tmp/met.txt" FS='\t' "$tmp/ev.tsv" >"$tmp/d" &&
    ok "--evaluate of data/floor-signal.tsv: every column as an independent evaluation of the history ($(cat "$tmp/d"))" ||
    notok "--evaluate shipped signal: $(cat "$tmp/d")"
[ "$(head -n 1 "$tmp/ev.tsv")" = "$(printf 'channel\tweighting\trms\trms_w\tpeak_w\tcrest\tmtvv\tvdv\ta8\tvdv8\ta8_action\ta8_limit\tvdv_action\tvdv_limit')" ] &&
    ok "--evaluate: the columns of DESIGN.md" || notok "--evaluate columns: $(head -n 1 "$tmp/ev.tsv")"
"$TFGEN" --signal data/floor-signal.tsv --evaluate | grep -q "the basic method (a_w) suffices" &&
    ok "--evaluate notes: no channel needs the additional methods" || notok "--evaluate notes"
# A shock (one large spike) makes the crest factor exceed 9: the note says so.
awk 'NR == 1 { print; next } NR == 2001 { $2 = 200 } { print $1 "\t" $2 }' data/floor-signal.tsv >"$tmp/shock.tsv"
"$TFGEN" --signal "$tmp/shock.tsv" --evaluate --output seat 2>&1 | grep -q "seat: crest factor .* > 9.*asks for the additional methods" &&
    ok "--evaluate notes: a crest factor above 9 asks for the additional methods" ||
    notok "--evaluate shock note: $("$TFGEN" --signal "$tmp/shock.tsv" --evaluate --output seat 2>&1 | grep crest)"

# --- --weighting-curve against the exact filter ---------------------------------
if [ $mp -eq 1 ]; then
    for w in Wb Wc Wd We Wf Wj Wk; do
        "$TFGEN" --weighting-curve $w --fmin 0.01 --fmax 1000 --points 61 --format tsv | sed 1d >"$tmp/wc.tsv"
        $oracle curve $w $(cut -f1 "$tmp/wc.tsv") | paste -d' ' - "$tmp/wc.tsv" | tr '\t' ' ' >"$tmp/wj.txt"
        awk '{ pi = 3.14159265358979324; re = $7 * cos($9 * pi / 180); im = $7 * sin($9 * pi / 180)
               d = sqrt((re - $4) ^ 2 + (im - $5) ^ 2) / $2; if (d > dm) dm = d
               e = ($7 - $2) / $2; if (e < 0) e = -e; if (e > em) em = e
               g = $8 - $3; if (g < 0) g = -g; if (g > gm) gm = g
               if (NR > 1) { j = $9 - prev; if (j < 0) j = -j; if (j > 60) jump = 1 } prev = $9 }
             END { printf "%.2g %.2g %.2g", em, dm, gm; exit !(em <= 1e-12 && dm <= 1e-12 && gm <= 1e-10 && !jump) }' \
            "$tmp/wj.txt" >"$tmp/d" && ok "--weighting-curve $w: |W|, dB and phase as the exact filter ($(cat "$tmp/d"))" ||
            notok "--weighting-curve $w: $(cat "$tmp/d")"
    done
    # Far outside the band |W| leaves a double's range (1e-300 Hz: 3e-600
    # for Wk): mag_db is still exact (1e-13 of 1 + |dB|), the sum of the
    # factors' gains, and a magnitude below 1e-308 (mag_db < -6160) is left
    # empty, never printed as 0 with -inf dB or as an overflow's NaN.
    for w in Wb Wc Wd We Wf Wj Wk; do
        "$TFGEN" --weighting-curve $w --fmin 1e-300 --fmax 1e300 --points 61 --format tsv | sed 1d >"$tmp/wx.tsv"
        $oracle curve $w $(cut -f1 "$tmp/wx.tsv") | tr ' ' '\t' | paste - "$tmp/wx.tsv" >"$tmp/wx.txt"
        awk -F '\t' '{ g = $8 - $3; if (g < 0) g = -g; g /= 1 + ($3 < 0 ? -$3 : $3); if (g > gm) gm = g
               if ($3 < -6160) { if ($7 != "") bad = 1 } else { e = ($7 - $2) / $2; if (e < 0) e = -e; if (e > em) em = e }
               if ($3 > -6000) { pi = 3.14159265358979324; p = $9 - atan2($5, $4) * 180 / pi
                   p -= 360 * int(p / 360); if (p > 180) p -= 360; if (p < -180) p += 360
                   if (p < 0) p = -p; if (p > pm) pm = p } }
             END { printf "%.2g %.2g %.2g", gm, em, pm; exit !(NR == 61 && gm <= 1e-13 && em <= 1e-12 && pm <= 1e-9 && !bad) }' \
            "$tmp/wx.txt" >"$tmp/d" && ok "--weighting-curve $w, 1e-300 to 1e300 Hz: dB, |W| (empty below 1e-308) and phase as the exact filter ($(cat "$tmp/d"))" ||
            notok "--weighting-curve $w, 1e-300 to 1e300 Hz: $(cat "$tmp/d")"
    done
fi
"$TFGEN" --weighting-curve wk --points 3 --format tsv | head -n 1 >"$tmp/h"
[ "$(cat "$tmp/h")" = "$(printf 'freq_hz\tmag\tmag_db\tphase_deg')" ] && ok "--weighting-curve: columns (names case-insensitive)" ||
    notok "--weighting-curve columns: $(cat "$tmp/h")"

# --- --bode --weighting: the filter's exact value multiplied in -----------------
"$TFGEN" --bode --quantity acc --output head --points 40 --format tsv | sed 1d >"$tmp/b0"
"$TFGEN" --bode --weighting Wk --output head --points 40 --format tsv | sed 1d >"$tmp/b1"
"$TFGEN" --weighting-curve Wk --points 40 --format tsv | sed 1d >"$tmp/b2"
paste "$tmp/b0" "$tmp/b1" "$tmp/b2" | awk -F'\t' '{ g = $5 - $2 - $9; p = $6 - $3 - $10; if (g < 0) g = -g
        if (p < 0) p = -p; if (g > gm) gm = g; if (p > pm) pm = p } END { exit !(NR == 40 && gm < 1e-9 && pm < 1e-9) }' &&
    ok "--bode --weighting Wk: gain and phase are the acceleration's plus the filter's" || notok "--bode --weighting"
"$TFGEN" --bode --weighting Wk --output head --points 3 | grep -q "^# weighted: gain and phase include the ISO 2631-1 weighting Wk" &&
    ok "--bode --weighting: a note says so" || notok "--bode --weighting note"

# --- figures -------------------------------------------------------------------
"$TFGEN" --signal data/floor-signal.tsv --evaluate --plot "$tmp/fig" >/dev/null 2>"$tmp/err" &&
    "$TFGEN" --psd data/floor-test.psd --weighting Wk --plot "$tmp/fig2" >/dev/null 2>>"$tmp/err" &&
    "$TFGEN" --model "$tmp/one.model" --step --weighting Wk --tmax 0.5 --plot "$tmp/fig3" >/dev/null 2>>"$tmp/err"
[ $? -eq 0 ] && [ "$(ls "$tmp/fig" | tr '\n' ' ')" = "evaluate.dat evaluate.gp signal.dat signal.gp " ] &&
    [ "$(ls "$tmp/fig2" | tr '\n' ' ')" = "psd.dat psd.gp " ] &&
    ok "--plot: signal and evaluation figures, PSD figure" || notok "--plot files: $(ls "$tmp/fig" "$tmp/fig2") $(cat "$tmp/err")"
if command -v gnuplot >/dev/null 2>&1; then
    for s in "$tmp/fig/signal.gp" "$tmp/fig/evaluate.gp" "$tmp/fig2/psd.gp" "$tmp/fig3/signal.gp"; do
        b=$(basename "$s" .gp)
        (cd "$(dirname "$s")" && gnuplot "$b.gp" >"$tmp/gp.out" 2>&1)
        [ $? -eq 0 ] && [ ! -s "$tmp/gp.out" ] && [ -s "$(dirname "$s")/$b.png" ] &&
            ok "--plot: $b.gp renders without a warning" || notok "--plot $b.gp: $(head -n 3 "$tmp/gp.out")"
    done
else
    ok "skipped: gnuplot not installed, figures not rendered"
fi

# Response spectra run on the sparse solve at any size (tests/cli_psd_sparse.sh),
# but their integration starts at the poles, the dense state space's
# eigenvalues: beyond 1000 masses refused at once, with the limit.
if command -v python3 >/dev/null 2>&1; then
    python3 bench/branched.py 1001 1 >"$tmp/b1001.model"
    printf '0.5 0.01\n5 0.1\n80 0.001\n' >"$tmp/band.psd"
    "$TFGEN" --model "$tmp/b1001.model" --psd "$tmp/band.psd" --evaluate >"$tmp/out" 2>"$tmp/err"
    status=$?
    [ "$status" -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
        grep -q "^tfgen: --psd: model '.*b1001.model' has 1001 masses: the response spectra's integration starts at the poles, the eigenvalues of the dense state space, limited to 1000 masses\$" "$tmp/err"
    checked "--psd beyond 1000 masses: refused at once with the poles' limit, nothing written"
fi
