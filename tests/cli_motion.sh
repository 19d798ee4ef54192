#!/bin/sh
# cli_motion.sh: motion inputs (motion MASS, motion ground, --input) and the
# outputs rel:A:B, link:NAME and reaction, in every report that takes them:
# closed forms of a mass on a moving base, a second method in 50-digit
# arithmetic (tests/mp_drive.py: absolute coordinates with the driven node's
# motion prescribed, where tfgen divides responses of a force model) from
# 1e-9 Hz to 1e15 Hz, the identities that tie the inputs together, Newton's
# law at a mass, and the time responses against the matrix exponential of an
# independently assembled system.
. "$(dirname "$0")/clilib.sh"

oracle=$(dirname "$0")/mp_drive.py
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the 50-digit comparisons"
    ok "skipped: no python3-mpmath"
    exit 0
fi

cat >"$tmp/base.model" <<'EOF'
# a mass on a spring and damper to a moving base
units si
mass m 12.345
link L m ground 3171.9 41.37
motion ground
output m rel:m:ground link:L reaction
EOF
cat >"$tmp/chain.model" <<'EOF'
units si
mass m1 3.217
mass m2 1.789
link a m1 ground 2345.6 12.34
link b m1 m2 987.65 4.321
motion ground
output m1 m2 rel:m2:m1 link:b reaction
EOF
# A driven mass d with a body that also leans on the fixed frame.
cat >"$tmp/held.model" <<'EOF'
units si
mass d 9.87
mass m1 2.468
mass m2 1.357
link a d m1 4321.5 23.45
link b m1 m2 1234.5 3.456
link c m2 ground 567.8 1.234
link e d ground 99 1
motion d
output m1 m2 rel:m1:d rel:m2:ground link:a link:c reaction
EOF
cp data/seated12-rigid-seat.model "$tmp/rigid.model"
cp data/seat-cushion.model "$tmp/cushion.model"
cp data/seated12.model "$tmp/paper.model"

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
            }
        }
        END { exit bad > 0 }' "$2" "$3"
}

# bode_vs_oracle LABEL MODEL INPUT OUTPUTS Q FREQS: each frequency alone
# (--points 1) against the oracle; a refusal (exit 2, one line) is allowed
# only outside 1e-6 Hz to 1e9 Hz.
bode_vs_oracle() {
    label=$1 model=$2 input=$3 outs=$4 q=$5
    shift 5
    iarg=""
    [ "$input" = "-" ] || iarg="--input $input"
    # shellcheck disable=SC2086
    python3 "$oracle" "$model" "$input" "$outs" "$q" "$@" >"$tmp/exact" || {
        notok "$label: the oracle failed"
        return
    }
    # the oracle names outputs as written, the table by their stems
    awk '{ gsub(/:/, "_", $1); print }' "$tmp/exact" >"$tmp/exact3"
    bad=0 refusals=0
    for f in "$@"; do
        # shellcheck disable=SC2086
        if "$TFGEN" --model "$model" $iarg --output "$outs" --quantity "$q" --fmin "$f" \
            --fmax "$f" --points 1 --format tsv >"$tmp/b.tsv" 2>"$tmp/e"; then
            compare "$label" "$tmp/exact3" "$tmp/b.tsv" >>"$tmp/diff" || bad=1
        else
            st=$?
            inside=$(awk -v a="$f" 'BEGIN { print (a >= 1e-6 && a <= 1e9) }')
            if [ "$st" -eq 2 ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && [ "$inside" -eq 0 ]; then
                refusals=$((refusals + 1))
            else
                echo "$label: $f Hz: exit $st: $(head -n 1 "$tmp/e")" >>"$tmp/diff"
                bad=1
            fi
        fi
    done
    if [ "$bad" -eq 0 ]; then
        ok "$label ($refusals refused)"
    else
        notok "$label: $(head -n 3 "$tmp/diff" | tr '\n' ';')"
    fi
    : >"$tmp/diff"
}

freqs="1e-9 1e-6 1e-3 0.37 2.9 11.7 1e3 1e6 1e9 1e15"
for q in disp vel acc; do
    bode_vs_oracle "mass on a moving base, $q" "$tmp/base.model" - m,rel:m:ground,link:L,reaction \
        "$q" $freqs
    bode_vs_oracle "two masses on a moving base, $q" "$tmp/chain.model" - \
        m1,m2,rel:m2:m1,link:b,reaction "$q" $freqs
    bode_vs_oracle "driven mass, body also on the fixed frame, $q" "$tmp/held.model" - \
        m1,m2,rel:m1:d,rel:m2:ground,link:a,link:c,reaction "$q" $freqs
done
for q in disp acc; do
    bode_vs_oracle "paper body on a rigid seat, $q" "$tmp/rigid.model" - \
        head,lumbar,rel:pelvis:lumbar,link:B,reaction "$q" $freqs
    bode_vs_oracle "paper body on a cushion, $q" "$tmp/cushion.model" - \
        seat,head,lumbar,rel:seat:ground,link:cushion,reaction "$q" $freqs
    bode_vs_oracle "paper body, force on the seat, new outputs, $q" "$tmp/paper.model" - \
        head,rel:pelvis:lumbar,rel:head:seat,link:L,link:G,reaction "$q" $freqs
    bode_vs_oracle "--input motion:seat on the paper model, $q" "$tmp/paper.model" motion:seat \
        head,rel:pelvis:lumbar,reaction "$q" $freqs
done

# The closed forms of a mass m on k, c to a base moving with acceleration a
# (s = j w): transmissibility (k + c s) / (m s^2 + c s + k), relative
# displacement -m / (m s^2 + c s + k), the link's force (k + c s) times it,
# and the reaction, minus the link's force: m at low frequency.
"$TFGEN" --model "$tmp/base.model" --quantity acc --fmin 0.05 --fmax 50 --points 37 --format tsv \
    >"$tmp/acc.tsv"
"$TFGEN" --model "$tmp/base.model" --quantity disp --fmin 0.05 --fmax 50 --points 37 --format tsv \
    >"$tmp/disp.tsv"
if python3 - "$tmp/acc.tsv" "$tmp/disp.tsv" <<'EOF'; then
import cmath, math, sys
m, k, c = 12.345, 3171.9, 41.37
def rows(path):
    with open(path) as fh:
        head = fh.readline().split("\t")
        for line in fh:
            v = [float(x) for x in line.split("\t")]
            yield v[0], {head[i]: 10 ** (v[i] / 20) * cmath.exp(1j * math.radians(v[i + 1]))
                         for i in range(1, len(v), 2)}
worst = 0.0
for (f, a), (_, d) in zip(rows(sys.argv[1]), rows(sys.argv[2])):
    s = 2j * math.pi * f
    den = m * s * s + c * s + k
    want = {"m_acc": (k + c * s) / den, "rel_disp": -m / den,
            "link": (k + c * s) * (-m / den), "reaction": (k + c * s) * m / den}
    got = {"m_acc": a["m_mag_db"], "rel_disp": d["rel_m_ground_mag_db"],
           "link": a["link_L_mag_db"], "reaction": a["reaction_mag_db"]}
    for key in want:
        worst = max(worst, abs(got[key] - want[key]) / abs(want[key]))
print("# worst relative difference from the closed forms: %.2g" % worst)
sys.exit(0 if worst < 1e-9 else 1)
EOF
    ok "mass on a moving base: transmissibility, relative displacement, link force, reaction in closed form"
else
    notok "mass on a moving base: closed forms"
fi

# The identity that ties the inputs together: with the seat driven, each
# mass's transmissibility is H_j / H_seat of the force-driven model, and the
# body's poles are the zeros of the seat's response to the force.
"$TFGEN" --model "$tmp/paper.model" --output seat,head,lumbar --fmin 0.3 --fmax 30 --points 23 \
    --format tsv >"$tmp/force.tsv"
"$TFGEN" --model "$tmp/rigid.model" --output head,lumbar --quantity acc --fmin 0.3 --fmax 30 \
    --points 23 --format tsv >"$tmp/trans.tsv"
if paste "$tmp/force.tsv" "$tmp/trans.tsv" | awk -F'\t' '
    function abs(x) { return x < 0 ? -x : x }
    function wrap(d) { d = d % 360; if (d > 180) d -= 360; if (d <= -180) d += 360; return d }
    NR > 1 {
        for (j = 0; j < 2; j++) {
            db = $(4 + 2 * j) - $2; ph = $(5 + 2 * j) - $3
            if (abs(db - $(9 + 2 * j)) > 8.7e-9 || abs(wrap(ph - $(10 + 2 * j))) > 1e-6) bad++
        }
    }
    END { exit bad > 0 }'; then
    ok "rigid seat: transmissibility of head and lumbar = H_j / H_seat of the force model"
else
    notok "rigid seat: transmissibility differs from H_j / H_seat"
fi
"$TFGEN" --model "$tmp/paper.model" --output seat --zeros --format tsv |
    awk -F'\t' 'NR > 1 { print $2, $3 }' | sort -g >"$tmp/zeros"
"$TFGEN" --model "$tmp/rigid.model" --poles --format tsv | awk -F'\t' 'NR > 1 { print $1, $2 }' |
    sort -g >"$tmp/poles"
if [ "$(wc -l <"$tmp/poles")" -eq 22 ] && paste -d' ' "$tmp/zeros" "$tmp/poles" | awk '
    function abs(x) { return x < 0 ? -x : x }
    { d = sqrt(($1 - $3) ^ 2 + ($2 - $4) ^ 2); r = sqrt($3 ^ 2 + $4 ^ 2); if (d > 1e-9 * r) bad++ }
    END { exit bad > 0 }'; then
    ok "rigid seat: the body's 22 poles are the zeros of the seat's response to the force"
else
    notok "rigid seat: poles differ from the seat's zeros"
fi

# rel:A:B is the difference of the two absolute responses, and the link
# forces at the pelvis sum to its mass times its acceleration (Newton):
# L pushes the pelvis by +f_L (seat first), A and B pull it by -f_A, -f_B.
"$TFGEN" --model "$tmp/rigid.model" --output pelvis,lumbar,rel:pelvis:lumbar --fmin 0.2 \
    --fmax 40 --points 19 --format tsv >"$tmp/rel.tsv"
"$TFGEN" --model "$tmp/rigid.model" --output pelvis,link:L,link:A,link:B --quantity acc \
    --fmin 0.2 --fmax 40 --points 19 --format tsv >"$tmp/newton.tsv"
if python3 - "$tmp/rel.tsv" "$tmp/newton.tsv" <<'EOF'; then
import cmath, math, sys
def table(path):
    out = []
    with open(path) as fh:
        fh.readline()
        for line in fh:
            v = [float(x) for x in line.split("\t")]
            out.append([10 ** (v[i] / 20) * cmath.exp(1j * math.radians(v[i + 1]))
                        for i in range(1, len(v), 2)])
    return out
worst = 0.0
for pel, lum, rel in table(sys.argv[1]):
    worst = max(worst, abs(rel - (pel - lum)) / max(abs(pel), abs(lum)))
for acc, fl, fa, fb in table(sys.argv[2]):
    worst = max(worst, abs(27.174 * acc - (fl - fa - fb)) / max(abs(fl), abs(fa), abs(fb)))
print("# worst relative difference: %.2g" % worst)
sys.exit(0 if worst < 1e-9 else 1)
EOF
    ok "rel:pelvis:lumbar = pelvis - lumbar, and Newton at the pelvis from the link forces"
else
    notok "rel or Newton identity"
fi

# Time responses against the matrix exponential of the chain on a moving
# base, assembled here in absolute coordinates with the base's velocity and
# displacement as states (mpmath, 30 digits): impulse, step, sine.
for rep in impulse step "sine 1.7,3.1"; do
    set -- $rep
    opt=--$1
    # shellcheck disable=SC2086
    "$TFGEN" --model "$tmp/chain.model" $opt ${2:-} --quantity all --tmax 1.5 --dt 0.01 \
        --format tsv >"$tmp/t.tsv"
    if python3 - "$tmp/t.tsv" "$1" "${2:-}" <<'EOF'; then
import sys
import mpmath as mp
mp.mp.dps = 30
m1, m2 = mp.mpf("3.217"), mp.mpf("1.789")
ka, ca, kb, cb = mp.mpf("2345.6"), mp.mpf("12.34"), mp.mpf("987.65"), mp.mpf("4.321")
# states: v1, z1, v2, z2, vg, zg (+ input states)
A = mp.matrix(6, 6)
A[0, 0] = -(ca + cb) / m1; A[0, 1] = -(ka + kb) / m1; A[0, 2] = cb / m1; A[0, 3] = kb / m1
A[0, 4] = ca / m1; A[0, 5] = ka / m1
A[1, 0] = 1
A[2, 0] = cb / m2; A[2, 1] = kb / m2; A[2, 2] = -cb / m2; A[2, 3] = -kb / m2
A[3, 2] = 1
A[5, 4] = 1
b = mp.matrix(6, 1); b[4] = 1
kind = sys.argv[2]
if kind == "impulse":
    F, x0, n = A, b, 6
elif kind == "step":
    F = mp.matrix(7, 7)
    for i in range(6):
        for j in range(6):
            F[i, j] = A[i, j]
        F[i, 6] = b[i]
    x0 = mp.matrix(7, 1); x0[6] = 1; n = 7
else:
    amp, hz = [mp.mpf(x) for x in sys.argv[3].split(",")]
    w = 2 * mp.pi * hz
    F = mp.matrix(8, 8)
    for i in range(6):
        for j in range(6):
            F[i, j] = A[i, j]
        F[i, 6] = amp * b[i]
    F[6, 7] = w; F[7, 6] = -w
    x0 = mp.matrix(8, 1); x0[7] = 1; n = 8
def outputs(x, u):
    v1, z1, v2, z2, vg, zg = [x[i] for i in range(6)]
    acc1 = sum(A[0, j] * x[j] for j in range(6))
    acc2 = sum(A[2, j] * x[j] for j in range(6))
    fb = kb * (z1 - z2) + cb * (v1 - v2)
    react = ka * (zg - z1) + ca * (vg - v1)
    return [z1, v1, acc1, z2, v2, acc2, z2 - z1, v2 - v1, acc2 - acc1, fb, react]
with open(sys.argv[1]) as fh:
    head = fh.readline().split("\t")
    rows = [[mp.mpf(x) for x in line.split("\t")] for line in fh]
want = [c for c in ("m1_disp", "m1_vel", "m1_acc", "m2_disp", "m2_vel", "m2_acc",
                    "rel_m2_m1_disp", "rel_m2_m1_vel", "rel_m2_m1_acc", "link_b_force",
                    "reaction_force")]
col = [head.index(c if c in head else c + "\n") if (c in head or c + "\n" in head) else -1
       for c in want]
assert -1 not in col, (head, want)
peak = [mp.mpf(0)] * len(want)
err = [mp.mpf(0)] * len(want)
for r in rows[::10]:
    t = r[0]
    x = mp.expm(F * t) * x0
    u = 0
    ex = outputs(x, u)
    for i in range(len(want)):
        err[i] = max(err[i], abs(ex[i] - r[col[i]]))
for r in rows:
    for i in range(len(want)):
        peak[i] = max(peak[i], abs(r[col[i]]))
worst = max(err[i] / peak[i] for i in range(len(want)))
print("# worst error relative to each curve's peak: %s" % mp.nstr(worst, 3))
sys.exit(0 if worst < 1e-8 else 1)
EOF
        ok "--$1 of the chain on a moving base: every curve within 1e-8 of its peak of the matrix exponential"
    else
        notok "--$1 of the chain on a moving base"
    fi
done

# The same for the paper's body on its seat driven (--input motion:seat),
# on the cushion and under the force with the new outputs: every curve of
# every output kind against the 30-digit matrix exponential of the system
# tests/mp_time.py assembles from the model file.
time_vs_oracle() {
    label=$1 model=$2 input=$3 outs=$4 rep=$5 arg=$6
    iarg=""
    [ "$input" = "-" ] || iarg="--input $input"
    kind=$rep
    [ -n "$arg" ] && kind="$rep:$arg"
    # shellcheck disable=SC2086
    if "$TFGEN" --model "$model" $iarg --output "$outs" --"$rep" $arg --quantity all --tmax 0.5 \
        --dt 0.005 --format tsv >"$tmp/tt.tsv" &&
        python3 "$(dirname "$0")/mp_time.py" "$model" "$input" "$outs" "$kind" "$tmp/tt.tsv" 20; then
        ok "$label"
    else
        notok "$label"
    fi
}
time_vs_oracle "--impulse of the paper's body, seat driven" "$tmp/paper.model" motion:seat \
    head,rel:pelvis:lumbar,link:B,reaction impulse ""
time_vs_oracle "--step of the paper's body, seat driven" "$tmp/paper.model" motion:seat \
    head,rel:pelvis:lumbar,link:B,reaction step ""
time_vs_oracle "--sine of the paper's body, seat driven" "$tmp/paper.model" motion:seat \
    head,rel:pelvis:lumbar,link:B,reaction sine 1.5,4.2
time_vs_oracle "--step of the body on the cushion" "$tmp/cushion.model" - \
    seat,head,rel:seat:ground,link:cushion,reaction step ""
time_vs_oracle "--impulse of the force on the seat, new outputs" "$tmp/paper.model" - \
    head,rel:pelvis:lumbar,link:L,reaction impulse ""

# --modes with a motion input: the body's on its held support, against the
# 50-digit eigenvalues of M^-1 K over the free masses (tests/mp_drive.py).
for mm in "rigid -" "cushion -" "paper motion:seat"; do
    set -- $mm
    iarg=""
    [ "$2" = "-" ] || iarg="--input $2"
    # shellcheck disable=SC2086
    "$TFGEN" --model "$tmp/$1.model" $iarg --modes --format tsv | awk -F'\t' 'NR > 1 { print $2 }' \
        >"$tmp/m1"
    python3 "$oracle" "$tmp/$1.model" "$2" modes >"$tmp/m2"
    if [ -s "$tmp/m1" ] && [ "$(wc -l <"$tmp/m1")" -eq "$(wc -l <"$tmp/m2")" ] &&
        paste -d' ' "$tmp/m1" "$tmp/m2" | awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-9 * $2) bad++ }
            END { exit bad > 0 }'; then
        ok "--modes of $1 $2: the held body's natural frequencies"
    else
        notok "--modes of $1 $2"
    fi
done

# --signal through a motion input: the first-order hold of every output
# kind against the 30-digit exponential of the model file's system
# (tests/mp_time.py), on 300 samples of the shipped floor record.
head -n 301 data/floor-signal.tsv >"$tmp/fs.tsv"
for mq in "cushion - seat,head,rel:seat:ground,link:cushion,reaction acc" \
    "cushion - head,rel:seat:ground,reaction disp" \
    "paper motion:seat head,rel:pelvis:lumbar,link:B,reaction acc"; do
    set -- $mq
    iarg=""
    [ "$2" = "-" ] || iarg="--input $2"
    # shellcheck disable=SC2086
    if "$TFGEN" --model "$tmp/$1.model" $iarg --signal "$tmp/fs.tsv" --output "$3" --quantity "$4" \
        --format tsv >"$tmp/sg.tsv" &&
        python3 "$(dirname "$0")/mp_time.py" "$tmp/$1.model" "$2" "$3" "signal:$tmp/fs.tsv" \
            "$tmp/sg.tsv" 3; then
        ok "--signal $1 $2 ($4): every curve within 1e-9 of its peak of the exact first-order hold"
    else
        notok "--signal $1 $2 ($4)"
    fi
done

# An absolute displacement beside relative motions and forces: under a floor
# acceleration of mean 0.3 m/s^2 the masses drift 60 m in 20 s while the
# spring between two moves by millimetres.  Those outputs must not be the
# small differences of drifting states (a three-mass chain's reaction was
# 1.4e-10 of its peak off that way, 7e-14 now): to 1e-12 of each peak.
printf 'units si\nmass a 3.7\nmass b 1.3\nmass c 0.61\nlink La a ground 52000 310\nlink Lab a b 8300 41\nlink Lbc b c 2900 7.3\nmotion ground\n' \
    >"$tmp/drift.model"
awk 'BEGIN { pi = 3.14159265358979324; print "t_s\tacc"
    for (k = 0; k <= 2000; k++) { t = k / 100
        printf "%.2f\t%.17g\n", t, 0.3 + sin(2 * pi * 3.1 * t) + 0.4 * sin(2 * pi * 17 * t) } }' \
    >"$tmp/drift.tsv"
for q in disp vel; do
    if "$TFGEN" --model "$tmp/drift.model" --signal "$tmp/drift.tsv" --output a,rel:c:a,link:Lbc,reaction \
        --quantity $q --format tsv >"$tmp/dr.tsv" &&
        python3 "$(dirname "$0")/mp_time.py" "$tmp/drift.model" - a,rel:c:a,link:Lbc,reaction \
            "signal:$tmp/drift.tsv" "$tmp/dr.tsv" 40 1e-12 >"$tmp/dr.txt"; then
        ok "--signal of a drifting floor ($q): relative motions and forces beside an absolute one to 1e-12 of their peaks"
    else
        notok "--signal of a drifting floor ($q): $(cat "$tmp/dr.txt")"
    fi
done

# --evaluate of the shipped floor record through the cushion: the input row
# and every output as an independent evaluation of the printed history
# (tests/mp_signal.py), and the SEAT value as the ratio of those a_w.
"$TFGEN" --model "$tmp/cushion.model" --signal data/floor-signal.tsv --weighting Wk --format tsv \
    >"$tmp/fl.tsv"
"$TFGEN" --model "$tmp/cushion.model" --signal data/floor-signal.tsv --evaluate --format tsv \
    >"$tmp/ev.tsv"
"$TFGEN" --model "$tmp/cushion.model" --signal data/floor-signal.tsv --evaluate >"$tmp/ev.txt"
python3 "$(dirname "$0")/mp_signal.py" metrics "$tmp/fl.tsv" 8 1 input_acc input_acc_w seat_acc \
    seat_acc_w head_acc head_acc_w lumbar_acc lumbar_acc_w >"$tmp/met.txt"
if awk 'FNR == 1 { f++ } f == 1 { v[$1] = $0; next } FNR > 1 { split($0, e, "\t")
        split(v[e[1] "_acc"], r, " "); split(v[e[1] "_acc_w"], w, " ")
        want[3] = r[2]; want[4] = w[2]; want[5] = w[3]; want[7] = w[5]; want[8] = w[6]
        for (i = 3; i <= 8; i++) if (i != 6) { d = (e[i] - want[i]) / want[i]; if (d < 0) d = -d; if (d > dm) dm = d }
        rows++ }
    END { exit !(rows == 4 && dm <= 1e-9) }' "$tmp/met.txt" FS='\t' "$tmp/ev.tsv"; then
    ok "--evaluate through the cushion: input, seat, head, lumbar as an independent evaluation"
else
    notok "--evaluate through the cushion"
fi
seat=$(awk '$1 == "seat_acc_w" { s = $2 } $1 == "input_acc_w" { i = $2 } END { printf "%.6g", s / i }' \
    "$tmp/met.txt")
if grep -qF "SEAT (ISO 10326-1) = a_w(seat) / a_w(input) = $seat:" "$tmp/ev.txt"; then
    ok "--evaluate through the cushion: SEAT $seat, the seat's a_w over the floor's"
else
    notok "--evaluate SEAT: want $seat, got $(grep SEAT "$tmp/ev.txt")"
fi
"$TFGEN" --model "$tmp/cushion.model" --signal data/floor-signal.tsv --evaluate --output link:cushion \
    >/dev/null 2>"$tmp/e"
if grep -qF "output 'link_cushion' is a force: ISO 2631-1 weights accelerations" "$tmp/e"; then
    ok "--evaluate of a force output is refused"
else
    notok "--evaluate of a force output: $(cat "$tmp/e")"
fi

# --peaks --weighting: each weighted peak is the maximum of the weighted
# --bode (the filter's value multiplied in, another path) on a fine grid
# around it: 2001 points over +-0.5 %, within 1e-5 relative in frequency
# and 1e-6 dB.
"$TFGEN" --model "$tmp/cushion.model" --peaks --weighting Wk --output seat,head --format tsv \
    >"$tmp/wp.tsv"
bad=0 npk=0
while IFS="$(printf '\t')" read -r name f db rest; do
    [ "$name" = output ] && continue
    npk=$((npk + 1))
    lo=$(awk -v f="$f" 'BEGIN { printf "%.17g", f * 0.995 }')
    hi=$(awk -v f="$f" 'BEGIN { printf "%.17g", f * 1.005 }')
    "$TFGEN" --model "$tmp/cushion.model" --weighting Wk --output "$name" --fmin "$lo" \
        --fmax "$hi" --points 2001 --format tsv >"$tmp/wb.tsv"
    awk -F'\t' -v f="$f" -v db="$db" 'NR > 1 && (best == "" || $2 > best) { best = $2; bf = $1 }
        END { d = (bf - f) / f; if (d < 0) d = -d; e = best - db; if (e < 0) e = -e
              exit !(d <= 1e-5 && e <= 1e-6) }' "$tmp/wb.tsv" || bad=$((bad + 1))
done <"$tmp/wp.tsv"
if [ "$npk" -ge 3 ] && [ "$bad" -eq 0 ]; then
    ok "--peaks --weighting Wk: $npk peaks, each the weighted Bode's maximum around it"
else
    notok "--peaks --weighting Wk: $bad of $npk peaks off the weighted Bode's maximum"
fi

# --sweep --weighting: each value's peaks are those of --peaks --weighting
# with the value --set; --figures --weighting draws the weighted Bode.
"$TFGEN" --model "$tmp/cushion.model" --sweep link.cushion.k=4000:6000:2 --weighting Wk \
    --output seat,head --format tsv >"$tmp/wsw.tsv"
"$TFGEN" --model "$tmp/cushion.model" --set link.cushion.k=6000 --peaks --weighting Wk \
    --output seat,head --fmin 0.1 --fmax 100 --format tsv >"$tmp/wpk.tsv"
if awk -F'\t' 'FNR == NR && FNR > 1 && $1 == 6000 { f[$2 " " $3] = $4; next }
    FNR != NR && FNR > 1 { n[$1]++; key = $1 " " n[$1]; if (!(key in f) || (f[key] - $2) ^ 2 > (1e-9 * $2) ^ 2) bad++; seen++ }
    END { exit !(seen >= 3 && !bad) }' "$tmp/wsw.tsv" "$tmp/wpk.tsv"; then
    ok "--sweep --weighting Wk: the weighted peaks of --peaks at each value"
else
    notok "--sweep --weighting Wk"
fi
if "$TFGEN" --model "$tmp/cushion.model" --figures "$tmp/wfig" --weighting Wk --output seat,head \
    >/dev/null && grep -q "motion of the ground, weighted Wk" "$tmp/wfig/fig20_bode.gp"; then
    ok "--figures --weighting Wk: the weighted Bode figure, titled so"
else
    notok "--figures --weighting Wk"
fi

# --peaks in closed form: |T| of a mass on a moving base peaks at
# w_n sqrt(sqrt(1 + 8 zeta^2) - 1) / (2 zeta), the relative displacement
# at w_n sqrt(1 - 2 zeta^2); and the rigid seat's head transmissibility
# peak is the force model's (--response-peaks transmissibility).
"$TFGEN" --model "$tmp/base.model" --peaks --quantity acc --output m --format tsv >"$tmp/pa.tsv"
"$TFGEN" --model "$tmp/base.model" --peaks --output rel:m:ground --format tsv >"$tmp/pd.tsv"
if python3 - "$tmp/pa.tsv" "$tmp/pd.tsv" <<'EOF'; then
import math, sys
m, k, c = 12.345, 3171.9, 41.37
wn, z = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
want = [wn * math.sqrt(math.sqrt(1 + 8 * z * z) - 1) / (2 * z), wn * math.sqrt(1 - 2 * z * z)]
got = [float(open(p).read().splitlines()[1].split("\t")[3]) for p in sys.argv[1:3]]
worst = max(abs(g - w) / w for g, w in zip(got, want))
print("# worst relative difference of the peak frequencies: %.2g" % worst)
sys.exit(0 if worst < 1e-9 else 1)
EOF
    ok "--peaks of a mass on a moving base at the closed-form frequencies"
else
    notok "--peaks of a mass on a moving base"
fi
"$TFGEN" --model "$tmp/rigid.model" --peaks --quantity acc --output head --format tsv |
    awk -F'\t' 'NR == 2 { print $2, $3 }' >"$tmp/p1"
"$TFGEN" --model "$tmp/paper.model" --response-peaks transmissibility --output head --format tsv |
    awk -F'\t' 'NR == 2 { print $3, $5 }' >"$tmp/p2"
if paste -d' ' "$tmp/p1" "$tmp/p2" | awk '
    function abs(x) { return x < 0 ? -x : x }
    { exit !(abs($1 - $3) <= 1e-9 * $3 && abs($2 - $4) <= 1e-8) }'; then
    ok "rigid seat: the head's transmissibility peak is the force model's"
else
    notok "rigid seat: head peak $(cat "$tmp/p1") vs $(cat "$tmp/p2")"
fi

# --response with a motion input: the rigid seat's apparent mass is the
# force model's body apparent mass (the seat's own 15 kg left out), and its
# transmissibility the force model's.
"$TFGEN" --model "$tmp/rigid.model" --response apparent-mass,transmissibility --output head \
    --fmin 0.3 --fmax 30 --points 9 --format tsv >"$tmp/r1.tsv"
"$TFGEN" --model "$tmp/paper.model" --response body-apparent-mass,transmissibility --output head \
    --fmin 0.3 --fmax 30 --points 9 --format tsv >"$tmp/r2.tsv"
if paste "$tmp/r1.tsv" "$tmp/r2.tsv" | awk -F'\t' '
    function abs(x) { return x < 0 ? -x : x }
    NR > 1 { for (c = 2; c <= 9; c++) if (abs($c - $(c + 9)) > 1e-9 * (abs($c) + 1e-300) && abs($c - $(c + 9)) > 1e-7) bad++ }
    END { exit bad > 0 }'; then
    ok "rigid seat: --response apparent-mass and transmissibility equal the force model's"
else
    notok "rigid seat: --response differs from the force model's"
fi

# --equations: the support's motion z0 on the right-hand side.
"$TFGEN" --model "$tmp/base.model" --equations >"$tmp/eq.txt"
if grep -qF "z1'' = 1/m1 (-BL z1' - KL z1 + BL z0' + KL z0)" "$tmp/eq.txt" &&
    grep -qF "L      m (1) - support z0" "$tmp/eq.txt"; then
    ok "--equations of a mass on a moving base: BL z0' + KL z0 on the right-hand side"
else
    notok "--equations of a mass on a moving base"
fi
"$TFGEN" --model "$tmp/rigid.model" --equations >"$tmp/eq2.txt"
if grep -qF "z1'' = 1/m1 (-(BA + BB + BL) z1' - (KA + KB + KL) z1 + BA z2' + KA z2 + BB z3' + KB z3 + BL z0' + KL z0)" "$tmp/eq2.txt"; then
    ok "--equations of the rigid seat: the pelvis driven through L"
else
    notok "--equations of the rigid seat: $(grep -A1 'mass 1 (pelvis)' "$tmp/eq2.txt" | tail -n 1)"
fi

# --zpk of the mass on a moving base in closed form: T = (c/m) (s + k/c) /
# (s^2 + (c/m) s + k/m), and -1 / (s^2 + ...) for the relative displacement.
"$TFGEN" --model "$tmp/base.model" --zpk --quantity acc --output m --format tsv >"$tmp/z1.tsv"
"$TFGEN" --model "$tmp/base.model" --zpk --output rel:m:ground --format tsv >"$tmp/z2.tsv"
if awk -F'\t' -v m=12.345 -v k=3171.9 -v c=41.37 '
    function abs(x) { return x < 0 ? -x : x }
    function near(a, b) { return abs(a - b) <= 1e-12 * abs(b) }
    FNR == 1 { file++ ; next }
    file == 1 && $2 == "gain" { ok1 += near($3, c / m) }
    file == 1 && $2 == "zero" { ok1 += near($3, -k / c) }
    file == 2 && $2 == "gain" { ok2 += near($3, -1) }
    file == 2 && $2 == "zero" { bad++ }
    $2 == "pole" { re[file] += $3; n[file]++ }
    END { exit !(ok1 == 2 && ok2 == 1 && !bad && n[1] == 2 && n[2] == 2 && near(re[1], -c / m) && near(re[2], -c / m)) }' \
    "$tmp/z1.tsv" "$tmp/z2.tsv"; then
    ok "--zpk of a mass on a moving base: gain c/m, zero -k/c; relative displacement gain -1, no zeros"
else
    notok "--zpk of a mass on a moving base"
fi

# --tf with exact trailing powers: a relative motion of the floating paper
# body under the force has exact zeros at s = 0 for its rigid-body poles.
"$TFGEN" --model "$tmp/paper.model" --tf --output rel:pelvis:lumbar --format tsv >"$tmp/tf.tsv" \
    2>/dev/null
if awk -F'\t' '$2 == "num" && ($3 == 0 || $3 == 1) && $4 != 0 { bad++ }
    $2 == "num" && ($3 == 0 || $3 == 1) { zeros++ }
    $2 == "den" && ($3 == 0 || $3 == 1) && $4 != 0 { bad++ }
    END { exit !(zeros == 2 && !bad) }' "$tmp/tf.tsv"; then
    ok "--tf rel:pelvis:lumbar under the force: numerator and denominator end in exactly s^2"
else
    notok "--tf rel:pelvis:lumbar: trailing coefficients not exactly 0"
fi

# --sweep with a motion input: each value's peaks are those of --peaks with
# the value --set.
"$TFGEN" --model "$tmp/cushion.model" --sweep link.cushion.k=3000:9000:3 --quantity acc \
    --output seat,rel:seat:ground --format tsv >"$tmp/sw.tsv"
"$TFGEN" --model "$tmp/cushion.model" --set link.cushion.k=6000 --peaks --quantity acc \
    --output seat,rel:seat:ground --fmin 0.1 --fmax 100 --format tsv >"$tmp/pk.tsv"
if awk -F'\t' 'FNR == NR && FNR > 1 && $1 == 6000 { f[$2 " " $3] = $4; next }
    FNR != NR && FNR > 1 { n[$1]++; key = $1 " " n[$1]; if (!(key in f) || (f[key] - $2) ^ 2 > (1e-9 * $2) ^ 2) bad++; seen++ }
    END { exit !(seen == 3 && !bad) }' "$tmp/sw.tsv" "$tmp/pk.tsv"; then
    ok "--sweep of the cushion's k: the peaks of --peaks at each value"
else
    notok "--sweep of the cushion's k"
fi

# --figures of a drive: the Bode and transfer-function figures, their
# titles naming the input, rendered when gnuplot is there.
if "$TFGEN" --model "$tmp/rigid.model" --quantity acc --output head,rel:pelvis:lumbar \
    --figures "$tmp/figs" >/dev/null && [ -f "$tmp/figs/fig20_bode.gp" ] &&
    [ -f "$tmp/figs/fig22_rel_pelvis_lumbar_tf.gp" ] && [ -f "$tmp/figs/modes.gp" ] &&
    grep -q "per unit input: motion of seat" "$tmp/figs/fig20_bode.gp"; then
    if command -v gnuplot >/dev/null 2>&1; then
        (cd "$tmp/figs" && gnuplot fig20_bode.gp && gnuplot fig22_rel_pelvis_lumbar_tf.gp) &&
            [ -s "$tmp/figs/fig20_bode.png" ] && ok "--figures of the rigid seat render" ||
            notok "--figures of the rigid seat do not render"
    else
        ok "--figures of the rigid seat written (no gnuplot to render them)"
    fi
else
    notok "--figures of the rigid seat"
fi

# Errors: one line naming the file and line (or the option), exit 2.
bad() {
    printf '%b' "$3" >"$tmp/bad.model"
    # shellcheck disable=SC2086
    "$TFGEN" --model "$tmp/bad.model" $4 >"$tmp/out" 2>"$tmp/err"
    st=$?
    if [ "$st" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -qF -- "$2" "$tmp/err" &&
        [ ! -s "$tmp/out" ]; then
        ok "$1"
    else
        notok "$1 (status $st, stderr: $(cat "$tmp/err"))"
    fi
}
m2="mass a 1.5\nmass b 2.5\nlink l a b 100 1\n"
bad "motion on a mass with no links" "bad.model:5: motion c: the mass has no links" \
    "${m2}mass c 1\nmotion c\n"
bad "motion leaves no degree of freedom" "bad.model:3: motion a: it is the only mass" \
    "mass a 1\nlink l a ground 1 1\nmotion a\n"
bad "motion ground without a ground link" "bad.model:4: motion ground: no link goes to ground" \
    "${m2}motion ground\n"
bad "--input motion:ground without a ground link" \
    "--input 'motion:ground': motion ground: no link goes to ground" "${m2}force a\n" \
    "--input motion:ground"
bad "--input of an unknown mass" "--input 'motion:zz': unknown mass 'zz'" "${m2}force a\n" \
    "--input motion:zz"
bad "--input of an unknown kind" "expected force:MASS, motion:MASS or motion:ground" \
    "${m2}force a\n" "--input push:a"
bad "the driven mass as an output, at its line" \
    "bad.model:5: output 'a' is the input's own motion (its transmissibility is 1)" \
    "${m2}motion a\noutput a\n"
bad "the driven mass against the fixed frame" \
    "bad.model:6: output 'rel:a:ground' is the input's own motion" \
    "${m2}link g b ground 1 1\nmotion a\noutput rel:a:ground\n"
bad "an output the motion cannot move" "bad.model:7: output 'c': no link path joins it to the input" \
    "${m2}mass c 1\nlink g c ground 1 1\nmotion a\noutput c\n"
bad "an output the motion cannot move, named by --output" \
    "--output: output 'c': no link path joins it to the input" \
    "${m2}mass c 1\nlink g c ground 1 1\nmotion a\noutput b\n" "--output c"
bad "the paper's check of a motion input" "--check-paper: the paper prints the responses of a force to masses, not of a motion input" \
    "${m2}motion a\noutput b\n" "--check-paper"

# --input motion:MASS on a model whose output line names MASS: it is left
# out with a note (the line was written for the force), the others stay.
"$TFGEN" --model "$tmp/paper.model" --input motion:seat --points 2 --format tsv >"$tmp/o.tsv" \
    2>"$tmp/e"
if grep -qF "note: output 'seat' of the model's output line is the input's own motion: left out" \
    "$tmp/e" && [ "$(head -n 1 "$tmp/o.tsv")" = "$(printf 'freq_hz\thead_mag_db\thead_phase_deg\tlumbar_mag_db\tlumbar_phase_deg')" ]; then
    ok "--input motion:seat leaves the seat out of the model's outputs with a note"
else
    notok "--input motion:seat and the model's output line"
fi
