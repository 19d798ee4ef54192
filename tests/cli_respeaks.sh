#!/bin/sh
# cli_respeaks.sh: --response-peaks against reference tables made by an
# earlier peak search (tests/respeaks/make_ref.sh, which certified every
# reached mass's response at every search frequency): the same peaks, to
# 1e-9 relative in frequency and magnitude, on the paper's models, the
# examples, motion inputs and random branched chains of 30 to 200 masses;
# a fine-grid search of a 111-mass chain's --response table; and a driving
# point with an undamped zero against closed forms.
. "$(dirname "$0")/clilib.sh"

sh tests/respeaks/make_ref.sh "$TFGEN" "$tmp" 2>"$tmp/err"
check "the reference runs succeed: $(head -c 300 "$tmp/err")" [ $? -eq 0 ]
# One python3 for every table (its start-up is most of this test's time):
# a line "NAME ok" or "NAME why" per reference.
python3 tests/cmp_peaks.py "$tmp" function,target f_hz,mag tests/respeaks/*.tsv >"$tmp/cmp" 2>&1
check "the comparison runs: $(tail -c 300 "$tmp/cmp" | tr "\n" " ")" [ $? -eq 0 ]
for ref in tests/respeaks/*.tsv; do
    name=$(basename "$ref")
    why=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ /, ""); print }' "$tmp/cmp")
    check "$name: the same peaks as the reference: $why" [ "$why" = ok ]
done

# The transmissibility to the far end of a 111-mass chain has a 0.002 dB
# bump at 1.8789 Hz (-102 dB) where, from 0.01 to 1000 Hz, one grid
# interval's slope went from -16 to -0.3 and its cubic turned just beyond
# the interval: the deepened grid halves an interval whose gain flattens
# that much.  Every maximum of a fine-grid search of the --response table
# above -300 dB is a reported peak (tests/finegrid_respeaks.py).
python3 bench/branched.py 111 47 >"$tmp/b111.model"
finegrid "111 masses' transmissibility" tests/finegrid_respeaks.py "$tmp/b111.model"

# A body whose driving point has an undamped zero (b on a spring alone)
# beside a damped branch (c): the apparent mass and the transmissibility
# to b are unbounded at sqrt(k_b / m_b); their finite peaks, and the
# transmissibility to c (a_c / a_a = z_c / (z_c - w^2 m_c), z = k + jwc,
# which shares that zero), are printed, the unbounded ones are notes.
# Against the closed forms' maxima at 40 digits.
cat >"$tmp/branch.model" <<'EOF2'
units si
mass a 10
mass b 2
mass c 1
link g a ground 10000 50
link lb a b 5000 0
link lc a c 3000 5
force a
output a b c
EOF2
"$TFGEN" --model "$tmp/branch.model" --response-peaks apparent-mass,transmissibility \
    --format tsv >"$tmp/branch.tsv" 2>"$tmp/branch.err"
check "an undamped zero of the driving point: --response-peaks prints the finite peaks" \
    [ $? -eq 0 ]
"$TFGEN" --model "$tmp/branch.model" --response-peaks apparent-mass,transmissibility \
    >"$tmp/branch.txt" 2>/dev/null
grep -q "^# apparent_mass: unbounded at 7.95774715 Hz, an undamped zero" "$tmp/branch.txt" &&
    grep -q "^# transmissibility_b: unbounded at 7.95774715 Hz" "$tmp/branch.txt" &&
    ! grep -q "^# transmissibility_c:" "$tmp/branch.txt"
checked "the unbounded ones are notes; the transmissibility to c, which shares the zero, is not"
if python3 -c 'import mpmath' 2>/dev/null; then
    python3 - "$tmp/branch.tsv" <<'EOF2' >"$tmp/branch.cmp" 2>&1
import sys
import mpmath as mp

mp.mp.dps = 40
m = {"a": 10, "b": 2, "c": 1}
link = {"b": (5000, 0), "c": (3000, 5)}


def z(k, c, w):
    return k + 1j * w * c


def apparent_mass(w):
    f = z(10000, 50, w) - w**2 * m["a"]
    for t, (k, c) in link.items():
        zt = z(k, c, w)
        f += zt * (-w**2 * m[t]) / (zt - w**2 * m[t])
    return f / (-w**2)


def trans(t):
    k, c = link[t]
    return lambda w: z(k, c, w) / (z(k, c, w) - w**2 * m[t])


funcs = {("apparent-mass", "a"): apparent_mass, ("transmissibility", "b"): trans("b"),
         ("transmissibility", "c"): trans("c")}
wz = mp.sqrt(mp.mpf(5000) / 2)
exact = []
for key, fn in funcs.items():
    g = lambda w: mp.log(abs(fn(w)))
    grid = [2 * mp.pi * mp.mpf(10) ** (-1 + 3 * mp.mpf(i) / 4000) for i in range(4001)]
    v = [g(w) for w in grid]
    for i in range(1, 4000):
        if v[i] > v[i - 1] and v[i] >= v[i + 1] and abs(grid[i] / wz - 1) > 1e-3:
            w = mp.findroot(lambda u: mp.diff(g, u), grid[i])
            exact.append((key, w / (2 * mp.pi), abs(fn(w))))
rows = [l.split("\t") for l in open(sys.argv[1]).read().splitlines()[1:]]
got = [((r[0], r[1]), float(r[2]), float(r[3])) for r in rows]
if len(got) != len(exact):
    sys.exit("%d peaks printed, %d exact: %s" % (len(got), len(exact), got))
worst = 0
for (kg, fg, mg), (ke, fe, me) in zip(sorted(got), sorted(exact)):
    if kg != ke:
        sys.exit("printed %s, exact %s" % (kg, ke))
    worst = max(worst, abs(fg / fe - 1), abs(mg / me - 1))
print("%d peaks, worst %.1e" % (len(got), worst))
sys.exit(0 if worst < 1e-9 else 1)
EOF2
    check "its finite peaks within 1e-9 of the closed forms at 40 digits: $(tail -n 1 "$tmp/branch.cmp")" \
        [ $? -eq 0 ]
fi
exit 0
