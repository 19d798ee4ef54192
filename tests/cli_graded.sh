#!/bin/sh
# cli_graded.sh: responses of models with a damper of 3.7e15 to 4.1e200
# N s/m beside springs of about 1 N/m.  -c/m on the state matrix's
# diagonal fails the Hessenberg solve's pivot test (a normwise condition
# estimate) far from any pole, where the response is well conditioned
# componentwise; the graded fallback (freqresp.c) gives it instead of
# refusing it as "at a pole".  Against tests/mp_response.py at enough
# digits to carry the damper's scale: --response, --peaks and --sweep.
. "$(dirname "$0")/clilib.sh"

oracle=$(dirname "$0")/mp_response.py
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the high-precision comparisons"
    ok "skipped: no python3-mpmath"
    exit 0
fi

# graded C K2: three masses, a held to ground by a C N s/m damper, the
# force on b; link l2's spring K2 N/m.
graded() {
    printf 'units si\nmass a 1.3\nmass b 0.7\nmass c 2.1\nlink l1 a ground 1.7 %s\n' "$1"
    printf 'link l2 a b %s 0.11\nlink l3 b c 0.9 0.05\nlink l4 c ground 1.1 43\nforce b\n' "$2"
    printf 'output a b c\n'
}

# responses NAME MODEL DIGITS FREQS: --response's four functions at each
# of FREQS (Hz), magnitude and the real and imaginary parts, within 1e-13
# of the function's magnitude of the oracle's.
responses() {
    freqs=$4
    : >"$tmp/tf"
    for f in $freqs; do
        "$TFGEN" --model "$2" --response apparent-mass,body-apparent-mass,impedance,transmissibility \
            --fmin "$f" --fmax "$f" --points 1 --format tsv 2>"$tmp/err" | tail -n +2 >>"$tmp/tf"
    done
    # shellcheck disable=SC2086
    MPDPS=$3 python3 "$oracle" "$2" response $freqs >"$tmp/mp"
    why=$(python3 - "$tmp/tf" "$tmp/mp" <<'PY'
import sys
rows = [list(map(float, l.split("\t"))) for l in open(sys.argv[1]) if l.strip()]
want = [l.split() for l in open(sys.argv[2])]
# tfgen's row: freq, then mag, phase, re, im per function in the order
# apparent mass, body apparent mass, impedance, transmissibility a, b, c.
names = ["apparent_mass", "body_apparent_mass", "impedance",
         "transmissibility_a", "transmissibility_b", "transmissibility_c"]
if not rows or len(want) != 6 * len(rows):
    print("%d rows, the oracle %d" % (len(rows), len(want)))
    sys.exit()
worst = 0.0
for i, row in enumerate(rows):
    for j, name in enumerate(names):
        w = want[i * 6 + j]
        assert w[0] == name, (w[0], name)
        mag, re, im = float(w[2]), float(w[4]), float(w[5])
        got = row[1 + 4 * j: 5 + 4 * j]
        for g, x in ((got[0], mag), (got[2], re), (got[3], im)):
            worst = max(worst, abs(g - x) / mag)
print("ok" if worst <= 1e-13 else "largest difference %.3g of the magnitude" % worst)
PY
)
    check "$1: $why $(head -c 200 "$tmp/err")" [ "$why" = ok ]
}

graded 3.7e15 2.3 >"$tmp/c15.model"
responses "a 3.7e15 N s/m damper: --response (all five were refused as at a pole)" \
    "$tmp/c15.model" 80 "1e-7 0.1 0.34 2.9 41"
# From 1e50 N s/m the fallback's own bound refuses below about 0.1 Hz.
graded 2.9e50 2.3 >"$tmp/c50.model"
responses "a 2.9e50 N s/m damper: --response from 0.2 Hz" "$tmp/c50.model" 160 "0.2 0.34 2.9 41"
graded 4.1e200 2.3 >"$tmp/c200.model"
responses "a 4.1e200 N s/m damper: --response from 0.2 Hz" "$tmp/c200.model" 500 "0.2 0.34 2.9 41"

# peaks MODEL: every output's --peaks row against the oracle's maximum
# near it: frequency within 1e-9 relative, gain within 1e-9 dB.
peaks_match() {
    "$TFGEN" --model "$1" $2 --format tsv 2>"$tmp/err" >"$tmp/pk"
    awk -F '\t' 'NR > 1 && $1 !~ /^#/ { print }' "$tmp/pk" >"$tmp/rows"
    python3 - "$tmp/rows" "$oracle" "$1" "$3" <<'PY'
import subprocess, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
col = int(sys.argv[4])  # the output's column; f_hz and mag_db follow it
args = []
for r in rows:
    args += [r[col], r[col + 1]]
if len(rows) < 3:
    print("%d peaks, want one per output" % len(rows))
    sys.exit()
out = subprocess.run(["python3", sys.argv[2], sys.argv[3], "disp", "--peak"] + args,
                     capture_output=True, text=True, env={"MPDPS": "60"}).stdout.split("\n")
worst_f = worst_db = 0.0
for r, o in zip(rows, out):
    name, _, f, db = o.split()
    worst_f = max(worst_f, abs(float(r[col + 1]) - float(f)) / float(f))
    worst_db = max(worst_db, abs(float(r[col + 2]) - float(db)))
print("ok" if worst_f <= 1e-9 and worst_db <= 1e-9 else
      "frequency off by %.3g relative, gain by %.3g dB" % (worst_f, worst_db))
PY
}
why=$(peaks_match "$tmp/c15.model" --peaks 0)
check "a 3.7e15 N s/m damper: --peaks, one per output, as the oracle's maxima: $why \
$(head -c 200 "$tmp/err")" [ "$why" = ok ]
# --sweep of l2's spring: the peaks at k2 = 1 against the model with k2 = 1.
"$TFGEN" --model "$tmp/c15.model" --sweep link.l2.k=1:3:2 --fmin 0.1 --fmax 10 --format tsv \
    2>"$tmp/err" | awk -F '\t' 'NR == 1 || $1 == 1' | cut -f2- >"$tmp/sweep"
graded 3.7e15 1 >"$tmp/k1.model"
why=$(python3 - "$tmp/sweep" "$oracle" "$tmp/k1.model" <<'PY'
import subprocess, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])][1:]
# columns: output, peak, f_hz, mag_db
args = []
for r in rows:
    args += [r[0], r[2]]
if len(rows) != 3:
    print("%d peaks at k2 = 1, want 3" % len(rows))
    sys.exit()
out = subprocess.run(["python3", sys.argv[2], sys.argv[3], "disp", "--peak"] + args,
                     capture_output=True, text=True, env={"MPDPS": "60"}).stdout.split("\n")
worst = max(abs(float(r[2]) - float(o.split()[2])) / float(o.split()[2]) for r, o in zip(rows, out))
print("ok" if worst <= 1e-9 else "frequency off by %.3g relative" % worst)
PY
)
check "a 3.7e15 N s/m damper: --sweep's peaks at k2 = 1 (it had no gain at 629 frequencies): $why \
$(head -c 200 "$tmp/err")" [ "$why" = ok ]
# A motion of the frame with a 1e12 N s/m damper from a to it: the drive's
# force model (the frame a free mass) has a double pole at 0 beside the
# damper's slow pole at -2.1e-12, which det Q cannot resolve; the drive
# needs only its zeros (its poles are the held body's), so --bode, --zpk
# and --peaks are answered (all three were refused).  With 1e50 N s/m the
# factored form has too few zeros in floating point: the Bode's values
# never came from it (its phase is then unwrapped), and the peaks take the
# sloped search on the held body's poles.  Against tests/mp_drive.py.
drive_oracle=$(dirname "$0")/mp_drive.py

# drive_bode NAME MODEL: --bode at five frequencies, within 1e-11 dB and
# 1e-9 degrees (modulo 360) of the oracle's.
drive_bode() {
    "$TFGEN" --model "$2" --bode --fmin 0.1 --fmax 10 --points 5 --format tsv >"$tmp/bode" \
        2>"$tmp/err"
    # shellcheck disable=SC2046
    python3 "$drive_oracle" "$2" - - disp $(tail -n +2 "$tmp/bode" | cut -f1) >"$tmp/mp"
    why=$(python3 - "$tmp/bode" "$tmp/mp" <<'PY'
import sys
rows = [l.split("\t") for l in open(sys.argv[1])][1:]
want = [l.split() for l in open(sys.argv[2])]
if len(rows) != 5 or len(want) != 15:
    print("%d rows, the oracle %d lines" % (len(rows), len(want)))
    sys.exit()
worst_db = worst_ph = 0.0
for i, r in enumerate(rows):
    for k in range(3):
        w = want[i * 3 + k]
        worst_db = max(worst_db, abs(float(r[1 + 2 * k]) - float(w[2])))
        d = (float(r[2 + 2 * k]) - float(w[3])) % 360.0
        worst_ph = max(worst_ph, min(d, 360.0 - d))
print("ok" if worst_db <= 1e-11 and worst_ph <= 1e-9 else
      "off by %.3g dB, %.3g degrees" % (worst_db, worst_ph))
PY
)
    check "$1: --bode: $why $(head -c 200 "$tmp/err")" [ "$why" = ok ]
}

# drive_peak NAME MODEL: --peaks' row of b at the oracle's maximum: its
# |H_b| at f (1 - d), f, f (1 + d), d = 1e-4, has its parabola's vertex
# (in ln f) within 1e-7 of f, about d^2 from the maximum.
drive_peak() {
    "$TFGEN" --model "$2" --peaks --format tsv >"$tmp/pk" 2>"$tmp/err"
    why=$(python3 - "$(awk -F '\t' '$1 == "b" { print $2 }' "$tmp/pk")" "$drive_oracle" "$2" <<'PY'
import math, subprocess, sys
if not sys.argv[1]:
    print("no peak of b")
    sys.exit()
f, d = float(sys.argv[1]), 1e-4
fs = [f * (1 - d), f, f * (1 + d)]
out = subprocess.run(["python3", sys.argv[2], sys.argv[3], "-", "b", "disp"] +
                     ["%.17g" % x for x in fs], capture_output=True, text=True).stdout
y = [float(l.split()[2]) for l in out.split("\n") if l]
u = [math.log(x) for x in fs]
den = (u[0] - u[1]) * (u[0] - u[2]) * (u[1] - u[2])
a = (u[2] * (y[1] - y[0]) + u[1] * (y[0] - y[2]) + u[0] * (y[2] - y[1])) / den
b = (u[2] ** 2 * (y[0] - y[1]) + u[1] ** 2 * (y[2] - y[0]) + u[0] ** 2 * (y[1] - y[2])) / den
peak = math.exp(-b / (2 * a))
print("ok" if a < 0 and abs(peak - f) / f <= 1e-7 else
      "the oracle's maximum is at %.12g Hz, tfgen's at %.12g" % (peak, f))
PY
)
    check "$1: --peaks of b at the oracle's maximum: $why $(head -c 200 "$tmp/err")" [ "$why" = ok ]
}

graded 1e12 2.3 | sed 's/^force b/motion ground/' >"$tmp/m12.model"
drive_bode "a moving frame with a 1e12 N s/m damper" "$tmp/m12.model"
drive_peak "a moving frame with a 1e12 N s/m damper" "$tmp/m12.model"
"$TFGEN" --model "$tmp/m12.model" --zpk --format tsv >"$tmp/zpk" 2>"$tmp/err"
python3 "$drive_oracle" "$tmp/m12.model" - - disp 0.03 0.3 2.9 >"$tmp/mp"
why=$(python3 - "$tmp/zpk" "$tmp/mp" <<'PY'
import math, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])][1:]
forms = {}
for r in rows:
    f = forms.setdefault(r[0], {"gain": None, "zero": [], "pole": []})
    if r[1] == "gain":
        f["gain"] = float(r[2])
    else:
        f[r[1]].append(complex(float(r[2]), float(r[3])))
lines = [l.split() for l in open(sys.argv[2])]
if len(forms) != 3 or len(lines) != 9:
    print("%d outputs, the oracle %d lines" % (len(forms), len(lines)))
    sys.exit()
worst = 0.0
for name, f_hz, _, _, re, im in lines:
    s, form = 2j * math.pi * float(f_hz), forms[name]
    h = form["gain"]
    for z in form["zero"]:
        h *= s - z
    for p in form["pole"]:
        h /= s - p
    want = complex(float(re), float(im))
    worst = max(worst, abs(h - want) / abs(want))
print("ok" if worst <= 1e-12 else "the factored form off by %.3g relative" % worst)
PY
)
check "a moving frame with a 1e12 N s/m damper: --zpk evaluated: $why $(head -c 200 "$tmp/err")" \
    [ "$why" = ok ]
graded 1e50 2.3 | sed 's/^force b/motion ground/' >"$tmp/m50.model"
drive_bode "a moving frame with a 1e50 N s/m damper (no factored form)" "$tmp/m50.model"
grep -q "no factored form for the phase's branch" "$tmp/err"
checked "and the note says why the phase is unwrapped"
drive_peak "a moving frame with a 1e50 N s/m damper (no factored form)" "$tmp/m50.model"
# --sweep of l2's spring on that frame: its peak of b at k2 = 1 is --peaks'
# of the model with k2 = 1 (both by the search without a factored form).
"$TFGEN" --model "$tmp/m50.model" --sweep link.l2.k=1:3:2 --fmin 0.1 --fmax 10 --format tsv \
    2>"$tmp/err" | awk -F '\t' '$1 == 1 && $2 == "b" { print $4 }' >"$tmp/sw"
graded 1e50 1 | sed 's/^force b/motion ground/' >"$tmp/m50k1.model"
"$TFGEN" --model "$tmp/m50k1.model" --peaks --fmin 0.1 --fmax 10 --format tsv 2>>"$tmp/err" |
    awk -F '\t' '$1 == "b" { print $2 }' >"$tmp/pk1"
[ -s "$tmp/sw" ] && awk -v a="$(cat "$tmp/sw")" -v b="$(cat "$tmp/pk1")" \
    'BEGIN { d = (a - b) / b; exit !(b > 0 && d < 1e-9 && d > -1e-9) }'
checked "and --sweep's peak of b at k2 = 1 is --peaks' of that model ($(cat "$tmp/sw") Hz) \
$(head -c 200 "$tmp/err")"
# A chain held to ground by a 2.1e-4 N s/m damper alone: its slow pole
# (-3.2e-6) and its lightest pair (-6.3e-8 +- 0.0905j) are at the rounding of
# the assembled K (row sums of 2.4e6 N/m springs), where det Q cannot settle
# them, so --poles is refused; --peaks places its grid with the solvers'
# values and prints every peak, certified, without the nearest-pole
# columns (it was refused).  Each peak at the oracle's maximum: the vertex
# of a 60-digit parabola through f (1 +- d), d = 1e-9, within 1e-9 of f.
cat >"$tmp/rough.model" <<'M'
units si
mass m0 2.6015
mass m1 65.1014
mass m2 0.00239134
mass m3 0.00509932
link l0 m0 m1 0.0205032 0
link l1 m1 m2 2.42706e+06 61.6643
link l2 m2 m3 3.28386 0
link l3 m3 ground 0 0.000214189
force m0
output m3 m2 m0
M
"$TFGEN" --model "$tmp/rough.model" --peaks --format tsv >"$tmp/pk" 2>"$tmp/err"
why=$(python3 - "$tmp/pk" "$tmp/rough.model" "$(dirname "$0")" <<'PY'
import sys
sys.path.insert(0, sys.argv[3])
import mpmath as mp
import mp_response as oracle
mp.mp.dps = 60
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])][1:]
model = oracle.parse(sys.argv[2])
if len(rows) != 5 or any(r[4:] != [""] * 4 for r in rows):
    print("%d peaks (want 5), or a nearest pole given" % len(rows))
    sys.exit()
def db(name, f):
    return 20 * mp.log10(abs(oracle.response(model, f, "disp")[name]))
worst = 0.0
for name, f_hz, mag, _ in (r[:4] for r in rows):
    f, d = mp.mpf(f_hz), mp.mpf("1e-9")
    fs = [f * (1 - d), f, f * (1 + d)]
    y = [db(name, x) for x in fs]
    u = [mp.log(x) for x in fs]
    den = (u[0] - u[1]) * (u[0] - u[2]) * (u[1] - u[2])
    a = (u[2] * (y[1] - y[0]) + u[1] * (y[0] - y[2]) + u[0] * (y[2] - y[1])) / den
    b = (u[2] ** 2 * (y[0] - y[1]) + u[1] ** 2 * (y[2] - y[0]) + u[0] ** 2 * (y[1] - y[2])) / den
    if not a < 0:
        print("%s at %s Hz: not a maximum of the oracle's gain" % (name, f_hz))
        sys.exit()
    worst = max(worst, float(abs(mp.exp(-b / (2 * a)) - f) / f))
print("ok" if worst <= 1e-9 else "a peak %.3g off the oracle's maximum" % worst)
PY
)
check "a chain on a damper alone: --peaks without nearest poles, at the oracle's maxima: $why \
$(head -c 200 "$tmp/err")" [ "$why" = ok ]
"$TFGEN" --model "$tmp/rough.model" --peaks 2>/dev/null |
    grep -q "^# no nearest pole is given: the grid's poles and zeros keep the solvers' values where"
checked "and the report says why no nearest pole is given"
"$TFGEN" --model "$tmp/rough.model" --poles >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q "could not be refined" "$tmp/err"
checked "and its --poles is refused (eig alone: the slow pole 3.7 times too fast)"
echo "# $n tests"
