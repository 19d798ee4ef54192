#!/bin/sh
# cli_poles_stiff.sh: --poles of models whose dampers span many orders, where
# eig of the state matrix keeps only the digits the two scales leave in a
# slow pole (|p| about k / c_max, |A| about c_max / m), against 800-digit
# eigenvalues (tests/mp_poles.py): every pole within 1e-13 of its modulus
# after the refinement on p^2 M + p B + K; and the refusal where that
# refinement would exceed its work limit.
. "$(dirname "$0")/clilib.sh"

oracle=$(dirname "$0")/mp_poles.py
if ! python3 -c 'import mpmath' 2>/dev/null; then
    echo "# python3-mpmath is missing: skipping the 800-digit comparisons"
    ok "skipped: no python3-mpmath"
    exit 0
fi

# against NAME MODEL [TOL [ZEROS_OF HELD_MODEL]]: tfgen's poles and the
# oracle's, pole by pole (both sorted by modulus), within TOL (1e-13) of the
# pole's modulus; with ZEROS_OF, the zeros of that output of MODEL against
# the poles of HELD_MODEL (the body held at the force's mass: a driving
# point's zeros).
against() {
    if [ -n "$4" ]; then
        "$TFGEN" --model "$2" --zeros --format tsv 2>"$tmp/err" |
            awk -F '\t' -v o="$4" '$1 == o { print $2 "\t" $3 }' >"$tmp/tf"
        python3 "$oracle" "$5" >"$tmp/mp"
    else
        "$TFGEN" --model "$2" --poles --format tsv 2>"$tmp/err" | tail -n +2 | cut -f1,2 >"$tmp/tf"
        python3 "$oracle" "$2" >"$tmp/mp"
    fi
    why=$(python3 - "$tmp/tf" "$tmp/mp" "${3:-1e-13}" <<'PY'
import sys
def poles(path):
    z = [complex(*map(float, l.split())) for l in open(path)]
    return sorted(z, key=lambda p: (abs(p), p.imag))
a, b = poles(sys.argv[1]), poles(sys.argv[2])
if len(a) != len(b) or not a:
    print("%d poles, the oracle %d" % (len(a), len(b)))
    sys.exit()
# a rigid-body pole: tfgen's exact 0, the oracle's defective pair ~1e-400 (0 as a float)
worst = max(abs(x - y) / abs(y) for x, y in zip(a, b) if not (x == 0 and abs(y) < 1e-300))
print("ok" if worst <= float(sys.argv[3]) else "largest difference %.3g of |p|" % worst)
PY
)
    check "$1: $why $(head -c 200 "$tmp/err")" [ "$why" = ok ]
}

two() {
    printf 'units si\nmass a 1.3\nmass b 0.7\nlink l1 a ground 1.7 %s\nlink l2 a b 2.3 0.11\nforce b\noutput a b\n' "$1"
}
two 3.7e6 >"$tmp/c6.model"
against "a 3.7e6 N s/m damper beside 1.7 N/m springs" "$tmp/c6.model"
two 4.1e10 >"$tmp/c10.model"
against "a 4.1e10 N s/m damper (eig alone: 4e-7 relative on the slow pole)" "$tmp/c10.model"
two 3.1e300 >"$tmp/c300.model"
against "a 3.1e300 N s/m damper (eig alone: the slow pole's sign wrong)" "$tmp/c300.model"
cat >"$tmp/three.model" <<'M'
units si
mass a 1.3
mass b 0.7
mass c 2.1
link l1 a ground 1.7 3.1e300
link l2 a b 2.3 0.11
link l3 b c 0.9 0.05
link l4 c ground 1.1 4.3e8
force b
output a b c
M
against "two slow poles, 6.8e-301 and 4.1e-9, beside a 2e8 pole and a 2.4e300 one" "$tmp/three.model"
# The driving point's zeros: the body held at b (its links to b go to ground).
cat >"$tmp/held.model" <<'M'
units si
mass a 1.3
mass c 2.1
link l1 a ground 1.7 3.1e300
link l2 a ground 2.3 0.11
link l3 c ground 0.9 0.05
link l4 c ground 1.1 4.3e8
force a
M
against "its driving point's zeros, 1.3e-300 and 4.7e-9 among them (the solver gave exactly 0 for both)" \
    "$tmp/three.model" 1e-13 b "$tmp/held.model"
cp data/seated12.model "$tmp/seated.model"
against "the paper's model, every pole refined (eig alone: 1.1e-14)" "$tmp/seated.model" 2e-15
# Two close real poles of a heavily damped mode, which no bound flags: eig
# gave them to 8.1e-9, det Q to 1.2e-10.
cat >"$tmp/close.model" <<'M'
units si
mass m0 0.188258
mass m1 1.21108
link l0 m0 ground 1.28434 2.78841
link l1 m1 m0 56.849 608.27
link l2 m1 m0 919892 39369.9
link l3 m0 m1 644.524 3.62104
force m1
output m0 m1
M
against "two close real poles of a heavily damped mode (eig alone: 8.1e-9)" "$tmp/close.model" 1e-9
# Link L at 0.1 kgf/m: a slow pole beside the floating body's double pole at
# 0, which eig gave to 7e-10 and the refinement to 1.2e-12 (Q's assembly
# rounds the soft spring into the stiff ones' sums: no finer).
sed 's/^link  L     seat      pelvis      2550 /link  L     seat      pelvis      0.1 /' data/seated12.model \
    >"$tmp/soft.model"
against "the paper's model with link L at 0.1 kgf/m (a slow pole beside the double pole at 0)" \
    "$tmp/soft.model" 1e-11

# 215 masses on a 1e12 N s/m damper: every pole is below the state matrix's
# rounding, and refining them all is beyond the work limit.
awk 'BEGIN { print "units si"; for (i = 0; i < 215; i++) printf "mass m%d %.4g\n", i, 1 + (i % 7) / 10;
             print "link g m0 ground 1000 1e12";
             for (i = 1; i < 215; i++) printf "link l%d m%d m%d 800 1.5\n", i, i - 1, i;
             print "force m0"; print "output m214" }' >"$tmp/long.model"
"$TFGEN" --model "$tmp/long.model" --poles >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
    grep -q "poles are below the rounding of the state matrix .*beyond the limit of 2e+09 roots x masses^3" "$tmp/err"
checked "215 masses on a 1e12 N s/m damper: refused at the refinement's work limit"
echo "# $n tests"
