#!/bin/sh
# cli_sparse.sh: --bode of a model beyond the dense limit, answered by the
# sparse second-order solve, against an independent 30-digit solve of the
# same tree (mpmath: leaves-first elimination, exact for a tree).
. tests/clilib.sh

if ! python3 -c 'import mpmath' 2>/dev/null; then
    ok "sparse --bode against 30 digits # skip python3-mpmath not installed"
    exit 0
fi

# A random tree of 5000 masses (each hangs on an earlier one), grounded at m0.
awk 'BEGIN { n = 5000; srand(11); print "units si";
             for (i = 0; i < n; i++) printf "mass m%d %.6g\n", i, 0.3 + rand();
             print "link g m0 ground 3000 4";
             for (i = 1; i < n; i++)
                 printf "link l%d m%d m%d %.6g %.6g\n", i, int(i * rand()), i, 800 + 2000 * rand(), 0.5 + rand();
             print "force m0"; print "output m0 m2500 m4999" }' >"$tmp/tree.model"
"$TFGEN" --model "$tmp/tree.model" --bode --fmin 0.05 --fmax 20 --points 4 --format tsv \
    >"$tmp/bode.tsv" 2>"$tmp/stderr"
check "--bode of a 5000-mass tree runs (the dense limit is 1000)" [ $? -eq 0 ]
check "its note says the sparse solve answered" grep -q 'sparse second-order solve' "$tmp/stderr"
python3 - "$tmp/tree.model" "$tmp/bode.tsv" >"$tmp/cmp" 2>&1 <<'PY'
import sys, mpmath as mp
mp.mp.dps = 30
mass, links = {}, []
for line in open(sys.argv[1]):
    f = line.split()
    if f and f[0] == 'mass': mass[f[1]] = mp.mpf(f[2])
    if f and f[0] == 'link': links.append((f[2], f[3], mp.mpf(f[4]), mp.mpf(f[5])))
idx = {name: int(name[1:]) for name in mass}
n = len(mass)
m = [mp.mpf(0)] * n
for name, v in mass.items(): m[idx[name]] = v
rows = [l.split('\t') for l in open(sys.argv[2]).read().splitlines()]
head, rows = rows[0], rows[1:]
outs = [int(c[1:].split('_')[0]) for c in head[1::2]]
bad = 0
for r in rows:
    w = 2 * mp.pi * mp.mpf(r[0])
    d = [-w * w * m[i] for i in range(n)]
    parent, y = [0] * n, [mp.mpc(0)] * n
    for a, b, k, c in links:
        Y = mp.mpc(k, w * c)
        if b == 'ground':
            d[idx[a]] += Y
            continue
        i, j = idx[a], idx[b]
        d[i] += Y; d[j] += Y
        child, par = max(i, j), min(i, j)
        parent[child], y[child] = par, Y
    for i in range(n - 1, 0, -1):        # leaves first: no fill in a tree
        d[parent[i]] -= y[i] ** 2 / d[i]
    z = [mp.mpc(0)] * n
    z[0] = 1 / d[0]
    for i in range(1, n):
        z[i] = y[i] * z[parent[i]] / d[i]
    for col, o in enumerate(outs):
        db = 20 * mp.log10(abs(z[o]))
        ph = mp.degrees(mp.arg(z[o]))
        gdb, gph = float(r[1 + 2 * col]), float(r[2 + 2 * col])
        dph = (gph - float(ph) + 180) % 360 - 180
        if abs(gdb - float(db)) > 8.7e-9 or abs(dph) > 1e-6:
            print('f', r[0], 'm%d' % o, 'got', gdb, gph, 'want', float(db), float(ph)); bad = 1
sys.exit(bad)
PY
check "gain within 1e-9 relative and phase within 1e-6 degrees of 30 digits: $(head -c 300 "$tmp/cmp")" \
    [ $? -eq 0 ]
exit 0
