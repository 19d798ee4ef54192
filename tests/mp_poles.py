#!/usr/bin/env python3
"""mp_poles.py MODEL: the poles of a small netlist (mass, link and units lines:
si, or kgf G, whose k and c are G times the numbers) as the eigenvalues of its state matrix in 800-digit arithmetic (mpmath), one
'RE IM' line each, sorted as tfgen sorts them (by modulus, then imaginary part).
800 digits (MPDPS in the environment sets another number) resolve a model
whose coefficients span 600 orders."""
import sys
import mpmath as mp

mp.mp.dps = int(__import__("os").environ.get("MPDPS", "800"))
names, mass, links, scale = {}, [], [], mp.mpf(1)
for line in open(sys.argv[1]):
    f = line.split('#')[0].split()
    if not f:
        continue
    if f[0] == 'units' and f[1] == 'kgf':
        scale = mp.mpf(f[2])
    elif f[0] == 'mass':
        names[f[1]] = len(mass)
        mass.append(mp.mpf(f[2]))
    elif f[0] == 'link':
        links.append((f[2], f[3], scale * mp.mpf(f[4]), scale * mp.mpf(f[5])))
n = len(mass)
K, B = mp.zeros(n), mp.zeros(n)
for a, b, k, c in links:
    for mat, v in ((K, k), (B, c)):
        i = names[a]
        mat[i, i] += v
        if b != 'ground':
            j = names[b]
            mat[j, j] += v
            mat[i, j] -= v
            mat[j, i] -= v
A = mp.zeros(2 * n)
for i in range(n):
    A[i, n + i] = 1
    for j in range(n):
        A[n + i, j] = -K[i, j] / mass[i]
        A[n + i, n + j] = -B[i, j] / mass[i]
ev = mp.eig(A, left=False, right=False)
for z in sorted(ev, key=lambda z: (abs(z), mp.im(z))):
    print(mp.nstr(mp.re(z), 20), mp.nstr(mp.im(z), 20))
