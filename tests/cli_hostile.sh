#!/bin/sh
# cli_hostile.sh: inputs that once got a wrong answer or a wrong message
# (found by mutating the models under data/ and examples/ and the command
# line), each refused with one line naming the cause, or answered right.
. "$(dirname "$0")/clilib.sh"

# stderr_is NAME FILE TEXT: passes when FILE holds exactly the line TEXT.
stderr_is() {
    if [ "$(cat "$2")" = "$3" ] && [ "$(wc -l <"$2")" -eq 1 ]; then
        ok "$1"
    else
        notok "$1"
        sed 's/^/# got: /' "$2"
    fi
}

# A force on a model's only mass holds no body: its link force and its
# reaction are (k + jwc) / (k - w^2 m + jwc) and 1.  The drive refused
# them as "the model has no mass".  Oracle: 30-digit mpmath of that closed
# form at the grid's frequencies.
cat >"$tmp/one.model" <<'EOF2'
mass a 2.5
link l a ground 3.7e3 12.3
force a
output link:l reaction a
EOF2
"$TFGEN" --model "$tmp/one.model" --bode --points 4 --fmin 0.37 --fmax 53 --format tsv \
    >"$tmp/one.tsv" 2>"$tmp/one.err"
checked "one mass, force outputs: --bode runs"
if python3 -c 'import mpmath' 2>/dev/null; then
    python3 - "$tmp/one.tsv" <<'EOF2'
import sys
from mpmath import mp, mpf, mpc, log10, arg, pi
mp.dps = 30
m, k, c = mpf('2.5'), mpf('3.7e3'), mpf('12.3')
bad = 0
rows = [l.split('\t') for l in open(sys.argv[1]) if l[0] != '#' and not l.startswith('freq')]
assert len(rows) == 4, rows
for r in rows:
    f = mpf(r[0]); s = mpc(0, 2 * pi * f)
    z = 1 / (m * s * s + c * s + k)
    want = [20 * log10(abs((k + c * s) * z)), arg((k + c * s) * z) * 180 / pi, 0, 0,
            20 * log10(abs(z)), arg(z) * 180 / pi]
    for got, w in zip(r[1:], want):
        if abs(mpf(got) - w) > mpf('1e-9') * (1 + abs(w)):
            print('# f', r[0], 'got', got, 'want', w); bad = 1
sys.exit(bad)
EOF2
    checked "one mass, force outputs: link force, reaction and motion against 30 digits"
else
    ok "skipped: no python3-mpmath"
fi
"$TFGEN" --model "$tmp/one.model" --tf >"$tmp/one.tf" 2>"$tmp/one.err" &&
    grep -q '^  num: 4.92 s + 1480$' "$tmp/one.tf"
checked "one mass, force outputs: --tf gives the link's numerator c/m s + k/m"

# -o naming an input of the run (by any path to it) would rename the report
# over it: the model file was replaced by its own poles.  Refused, the
# input left as it was.
cp examples/seat.model "$tmp/in.model"
cp data/floor-test.psd "$tmp/in.psd"
ln -s in.model "$tmp/link.model"
"$TFGEN" --model "$tmp/in.model" --poles -o "$tmp/in.model" 2>"$tmp/err"
[ $? -eq 2 ] && cmp -s examples/seat.model "$tmp/in.model"
checked "-o the model file: exit 2, the model intact"
stderr_is "-o the model file: one line" "$tmp/err" \
    "tfgen: -o '$tmp/in.model' is the --model file '$tmp/in.model': the report would replace it"
"$TFGEN" --model "$tmp/in.model" --poles -o "$tmp/link.model" 2>"$tmp/err"
[ $? -eq 2 ] && cmp -s examples/seat.model "$tmp/in.model" && [ -L "$tmp/link.model" ]
checked "-o a symbolic link to the model file: exit 2, both intact"
"$TFGEN" --model "$tmp/in.model" --psd "$tmp/in.psd" -o "$tmp/../$(basename "$tmp")/in.psd" \
    2>"$tmp/err"
[ $? -eq 2 ] && cmp -s data/floor-test.psd "$tmp/in.psd" && grep -q "is the --psd file" "$tmp/err"
checked "-o the --psd file by another spelling: exit 2, the spectrum intact"
"$TFGEN" --model "$tmp/in.model" --poles -o "$tmp/poles.txt" && [ -s "$tmp/poles.txt" ]
checked "-o another file still works"

# --response --plot on a motion input titled its figure "force at mass"
# with m->force as a mass index: the rigid seat's was called a force, the
# moving frame's (m->force is ground) read before the masses (an
# AddressSanitizer report; garbage or nothing in the title otherwise).
"$TFGEN" --model data/seat-cushion.model --response transmissibility --plot "$tmp/pc" \
    >/dev/null 2>&1 &&
    grep -q '^set multiplot title "Transmissibility (acceleration over the input'"'"'s), motion of the ground" ' \
        "$tmp/pc/response_transmissibility.gp"
checked "--response --plot on motion ground: the title names the moving frame"
"$TFGEN" --model data/seated12-rigid-seat.model --output head --response apparent-mass --plot "$tmp/pr" \
    >/dev/null 2>&1 &&
    grep -q '^set multiplot title "Apparent mass F/a, motion of seat" ' \
        "$tmp/pr/response_apparent_mass.gp"
checked "--response --plot on a rigid seat: the title names its motion"

# The outputs are the transmissibilities' targets alone: --response
# apparent-mass on a model whose output line has rel:A:B was refused as
# "the transmissibility targets are masses".  Its table must be the one
# the mass outputs give, and its low-frequency limit the held body's mass.
"$TFGEN" --model data/seated12-rigid-seat.model --response apparent-mass,impedance --format tsv \
    >"$tmp/am_rel.tsv" 2>"$tmp/err" &&
    "$TFGEN" --model data/seated12-rigid-seat.model --output head --response apparent-mass,impedance \
        --format tsv >"$tmp/am_head.tsv" 2>>"$tmp/err" &&
    grep -v '^#' "$tmp/am_rel.tsv" >"$tmp/am_rel.rows" && grep -v '^#' "$tmp/am_head.tsv" >"$tmp/am_head.rows" &&
    cmp -s "$tmp/am_rel.rows" "$tmp/am_head.rows" && [ "$(wc -l <"$tmp/am_rel.rows")" -eq 501 ]
checked "--response apparent-mass with a rel output: the table of the mass outputs"
"$TFGEN" --model data/seated12-rigid-seat.model --response apparent-mass --fmin 1e-4 --fmax 1e-4 \
    --points 1 --format tsv 2>"$tmp/err" |
    awk -F'\t' -v m="$(awk '$1 == "mass" && $2 != "seat" { s += $3 } END { printf "%.17g", s }' \
        data/seated12-rigid-seat.model)" \
        '$1 !~ /^#|^freq/ { d = $2 - m; if (d < 0) d = -d; bad = d > 1e-6 * m } END { exit bad }'
checked "--response apparent-mass with a rel output: 1e-4 Hz gives the held body's mass"

# A spectrum whose neighbouring values are far apart (1e-320 between 0.02
# and 5e-5): the slope's ratio and the power of the log-log line
# overflowed, and the r.m.s. printed as -nan with exit status 0.  Oracle:
# the input's mean square in closed form, sum S_i f_i (r^(a+1) - 1)/(a+1),
# in 50-digit mpmath; the responses must be finite.
printf '0.5 2e-4\n1 0.002\n2 0.02\n5 0.02\n20 1e-320\n80 5e-5\n' >"$tmp/far.psd"
"$TFGEN" --model data/seated12-rigid-seat.model --psd "$tmp/far.psd" >"$tmp/far.txt" 2>"$tmp/err" &&
    ! grep -Eqi '(^|[^a-z])(nan|inf)([^a-z]|$)' "$tmp/far.txt"
checked "--psd with a 1e-320 point: every r.m.s. finite"
if python3 -c 'import mpmath' 2>/dev/null; then
    python3 - "$tmp/far.txt" <<'EOF2'
import re, sys
from mpmath import mp, mpf, log, sqrt
mp.dps = 50
pts = [('0.5', '2e-4'), ('1', '0.002'), ('2', '0.02'), ('5', '0.02'), ('20', '1e-320'),
       ('80', '5e-5')]
f = [mpf(a) for a, _ in pts]; s = [mpf(b) for _, b in pts]
ms = 0
for i in range(len(f) - 1):
    a1 = log(s[i + 1] / s[i]) / log(f[i + 1] / f[i]) + 1
    ms += s[i] * f[i] * ((f[i + 1] / f[i]) ** a1 - 1) / a1
got = re.search(r'r\.m\.s\. ([0-9.e+-]+) m/s\^2', open(sys.argv[1]).read()).group(1)
sys.exit(0 if abs(mpf(got) / sqrt(ms) - 1) < mpf('1e-9') else 1)
EOF2
    checked "--psd with a 1e-320 point: the input r.m.s. against 50 digits"
else
    ok "skipped: no python3-mpmath"
fi

# A spectrum whose mean square overflows (1e308 (m/s^2)^2/Hz up to 1e300
# Hz): the r.m.s. printed as inf and the responses' as -nan, exit 0.
printf '0.5 2e-4\n1 2e-3\n5 0.02\n1e300 1e308\n' >"$tmp/huge.psd"
for e in "" --evaluate; do
    "$TFGEN" --model data/seat-cushion.model --psd "$tmp/huge.psd" $e -o "$tmp/huge.out" 2>"$tmp/err"
    [ $? -eq 2 ] && [ ! -e "$tmp/huge.out" ]
    checked "--psd ${e:-alone} overflowing its mean square: exit 2, no output"
    stderr_is "--psd ${e:-alone} overflowing its mean square: one line" "$tmp/err" \
        "tfgen: $tmp/huge.psd: the input's mean square (the PSD integrated over 0.5 to 1e+300 Hz) overflows a double; rescale the spectrum"
done

# A first line whose first field starts like a number but is none (a
# mistyped first sample) was taken for the header and dropped unseen.
printf '1.0x 2\n0.001 3\n0.002 1\n' >"$tmp/typo.tsv"
"$TFGEN" --signal "$tmp/typo.tsv" --evaluate -o "$tmp/typo.out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -e "$tmp/typo.out" ]
checked "--signal with a mistyped first sample: exit 2, no output"
stderr_is "--signal with a mistyped first sample: its line" "$tmp/err" \
    "tfgen: $tmp/typo.tsv:1: time '1.0x' is not a number"
printf 't_s acc\n0 1\n0.001 3\n0.002 1\n' >"$tmp/head.tsv"
"$TFGEN" --signal "$tmp/head.tsv" >"$tmp/head.out" 2>"$tmp/err" &&
    grep -q '3 samples' "$tmp/head.out"
checked "--signal with a header line: still skipped, 3 samples"

# The undamped poles scale K by 1/sqrt(m_i m_j): with masses of 1e-300 kg
# the product underflowed to 0, and the poles came out all 0 (a silently
# wrong table), or dsyev refused a NaN ("dsyev failed (info = -5)").
# Closed form: a free pair m1, m2 on a spring k has w^2 = k (1/m1 + 1/m2),
# here 1e-300 (1e300 + 1e300/3) = 4/3.
printf 'mass a 1e-300\nmass b 3e-300\nlink l a b 1e-300 0\nforce a\n' >"$tmp/tiny.model"
"$TFGEN" --model "$tmp/tiny.model" --poles --format tsv 2>"$tmp/err" |
    awk -F'\t' '$1 !~ /^#|^re/ { n++; if ($3 + 0 != 0) { d = $3 - sqrt(4 / 3); if (d < 0) d = -d; if (d < 1e-13) w++ } }
        END { exit !(n == 4 && w == 2) }'
checked "--poles with 1e-300 kg masses: the spring's pair at sqrt(4/3) rad/s"
printf 'mass a 1e-300\nmass b 1e300\nforce a\n' >"$tmp/free.model"
"$TFGEN" --model "$tmp/free.model" --modes --damped >"$tmp/free.out" 2>"$tmp/err" &&
    [ "$(grep -c '^ *[12]  *0  *0  *-' "$tmp/free.out")" -eq 2 ]
checked "--modes --damped with 1e-300 and 1e300 kg masses, no links: two rigid-body modes"

# An input named as a figure file in the figure directory was replaced by
# the figure (--psd d/psd.dat --plot d: the spectrum became the plot's
# data; --model d/fig20_bode.gp --figures=d likewise).  Refused first.
mkdir -p "$tmp/fd"
cp data/floor-test.psd "$tmp/fd/psd.dat"
"$TFGEN" --psd "$tmp/fd/psd.dat" --plot "$tmp/fd/" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && cmp -s data/floor-test.psd "$tmp/fd/psd.dat" && [ "$(ls "$tmp/fd")" = psd.dat ]
checked "--psd d/psd.dat --plot d: exit 2, the spectrum intact, nothing written"
stderr_is "--psd d/psd.dat --plot d: one line" "$tmp/err" \
    "tfgen: the --psd file '$tmp/fd/psd.dat' has a figure file's name in the figure directory '$tmp/fd/', where a figure would replace it"
cp examples/seat.model "$tmp/fd/fig20_bode.gp"
(cd "$tmp/fd" && "$TFGEN" --model fig20_bode.gp --figures=. >/dev/null 2>&1)
[ $? -eq 2 ] && cmp -s examples/seat.model "$tmp/fd/fig20_bode.gp"
checked "--model fig20_bode.gp --figures=.: exit 2, the model intact"
cp data/floor-test.psd "$tmp/fd/floor.dat"
"$TFGEN" --psd "$tmp/fd/floor.dat" --plot "$tmp/fd" >/dev/null 2>&1 && [ -s "$tmp/fd/psd.gp" ] &&
    cmp -s data/floor-test.psd "$tmp/fd/floor.dat"
checked "--psd d/floor.dat --plot d (no figure's name): runs"

# One parameter given two values: the --sweep overwrote a --set of the
# same parameter silently (the header listed both), and of two --set of
# one parameter the last won.  Refused, with both.
"$TFGEN" --sweep mass.seat=1:2:3 --set mass.seat=4 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && [ "$(head -n 1 "$tmp/err")" = "tfgen: --set mass.seat=4 and --sweep mass.seat=1:2:3: the sweep sets mass.seat at each of its values" ]
checked "--set and --sweep of one parameter: refused"
"$TFGEN" --set link.L.k=2000 --set link.L.k=3000 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && [ "$(head -n 1 "$tmp/err")" = "tfgen: --set link.L.k given twice ('link.L.k=2000' and 'link.L.k=3000')" ]
checked "--set of one parameter twice: refused"
"$TFGEN" --set link.L.k=2000 --set link.L.c=30 --points 3 >/dev/null 2>&1
checked "--set of a link's k and its c: both taken"

# A control byte in a data file (an escape sequence) was quoted raw to the
# terminal in the message about its field; it is refused as in a model.
printf 't acc\n0 1\n0.001 \0333\n' >"$tmp/esc.tsv"
"$TFGEN" --signal "$tmp/esc.tsv" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ]
checked "--signal with an ESC byte: exit 2"
stderr_is "--signal with an ESC byte: its line and column, the byte in hex" "$tmp/err" \
    "tfgen: $tmp/esc.tsv:3: not a text file (byte 0x1b at column 7)"

# Option values are decimal, as model numbers are: strtod took a leading
# blank and hexadecimal (--fmin 0x1p3 ran at 8 Hz), and strtoull negated
# " -5" to 18446744073709551611 points.
for a in "--fmin 0x1p3" "--fmax  50" "--dt 0x1p-10" "--points  5" "--points  -5" "--digits 0x4"; do
    set -- $a
    "$TFGEN" "$1" "$(printf '%s' "$a" | sed 's/^[^ ]* //')" >/dev/null 2>"$tmp/err"
    [ $? -eq 2 ] && grep -q "^tfgen: $1: expected a" "$tmp/err"
    checked "$1 '$(printf '%s' "$a" | sed 's/^[^ ]* //')': refused as no decimal number"
done
"$TFGEN" --fmin .5 --fmax 5e1 --points 3 >/dev/null 2>&1
checked "--fmin .5 --fmax 5e1 --points 3: decimal forms still taken"
"$TFGEN" --sine 0x1,3 >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "^tfgen: --sine: expected AMP\[,HZ\], got '0x1,3'" "$tmp/err"
checked "--sine 0x1,3: refused as no decimal number"
"$TFGEN" --sweep 'mass.seat=0x1:2:3' >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "FROM and TO must be finite numbers" "$tmp/err"
checked "--sweep mass.seat=0x1:2:3: refused as no decimal number"

# A --set whose values overflow the state space was reported at
# "m.model with --set link.L.k=1e308:18:", the suffix the reports name
# the model by set before the line number: FILE:LINE is now the file's.
"$TFGEN" --model data/seated12.model --set link.L.k=1e308 --poles >/dev/null 2>"$tmp/err"
[ $? -eq 2 ]
checked "--set link.L.k=1e308: exit 2"
stderr_is "--set link.L.k=1e308: FILE:LINE of the seat's mass line" "$tmp/err" \
    "tfgen: data/seated12.model:18: mass 'seat': its links' k/m or c/m overflows a double; rescale the model's units"
"$TFGEN" --model data/seat-cushion.model --set mass.head=5.5 --modes 2>/dev/null | sed -n 2p |
    grep -q '^# model data/seat-cushion.model with --set mass.head=5.5: '
checked "--set on a moving frame: --modes still names the model with its --set"

# A data file whose first line has an empty field (",,", a leading comma)
# had its header test read field[0], which split() never set: a crash
# (SIGSEGV, under AddressSanitizer and without).  Refused at its line.
for t in ',,' ',1 2\n3 4\n'; do
    printf "$t" >"$tmp/comma.psd"
    what=$(head -n 1 "$tmp/comma.psd")
    "$TFGEN" --psd "$tmp/comma.psd" -o "$tmp/comma.out" 2>"$tmp/err"
    [ $? -eq 2 ] && [ ! -e "$tmp/comma.out" ]
    checked "--psd, first line '$what': exit 2, no output"
    stderr_is "--psd, first line '$what': the empty field at line 1" "$tmp/err" \
        "tfgen: $tmp/comma.psd:1: expected 2 columns (frequency, PSD), found an empty field"
done
