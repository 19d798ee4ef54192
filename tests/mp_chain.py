#!/usr/bin/env python3
"""mp_chain.py MODEL FREQ_HZ MASS...: a force-input model's displacement
responses at one frequency by a 60-digit dense solve of
(K - w^2 M + j w C) z = f (the force on the first mass), printed as
'MASS dB phase_deg'.  It made the reference values of
tests/cli_bode_sparse.sh (bench/branched.py models)."""
import mpmath as mp, sys
mp.mp.dps = 60
path, fhz = sys.argv[1], float(sys.argv[2])
mass = {}; names = []; links = []
for line in open(path):
    t = line.split()
    if not t: continue
    if t[0] == 'mass': mass[t[1]] = mp.mpf(t[2]); names.append(t[1])
    if t[0] == 'link': links.append((t[2], t[3], mp.mpf(t[4]), mp.mpf(t[5])))
idx = {n: i for i, n in enumerate(names)}; n = len(names)
w = 2 * mp.pi * mp.mpf(fhz)
A = mp.matrix(n, n)
for i, nm in enumerate(names): A[i, i] += -w**2 * mass[nm]
for a, b, k, c in links:
    z = k + 1j * w * c
    ia = idx[a]
    A[ia, ia] += z
    if b != 'ground':
        ib = idx[b]; A[ib, ib] += z; A[ia, ib] -= z; A[ib, ia] -= z
rhs = mp.matrix(n, 1); rhs[0] = 1
x = mp.lu_solve(A, rhs)
for o in sys.argv[3:]:
    v = x[idx[o]]
    print(o, mp.nstr(20 * mp.log10(abs(v)), 12), mp.nstr(mp.degrees(mp.arg(v)), 12))
