#!/usr/bin/env python3
"""mp_psd.py MODEL PSD QUANTITY MASS...: the r.m.s. response of masses of a
chain model (each link 'l<i>' joins m<i-1> and m<i>, 'g' joins m0 to
ground, the force on m0: tests/clilib.sh chain_model) to the stationary
random force of the PSD file (frequency Hz, PSD N^2/Hz; straight lines on
log-log axes, zero outside), by 30-digit arithmetic: the tridiagonal
system (K - w^2 M + j w C) z = e_0 solved by elimination at every node,
|(j w)^q z|^2 S(f) integrated over the PSD's range by mpmath's quad in
ln f, split at the PSD's points and at every local maximum of the
integrand found on a fine grid (the resonances).  Prints 'MASS rms'.  It
made the reference values of tests/cli_psd_sparse.sh."""
import mpmath as mp
import sys

mp.mp.dps = 30
path, psdpath, qname = sys.argv[1], sys.argv[2], sys.argv[3]
power = {'disp': 0, 'vel': 1, 'acc': 2}[qname]
mass, k, c = [], {}, {}
for line in open(path):
    t = line.split()
    if not t:
        continue
    if t[0] == 'mass':
        mass.append(mp.mpf(t[2]))
    if t[0] == 'link':
        i = 0 if t[3] == 'ground' else int(t[3][1:])
        k[i], c[i] = mp.mpf(t[4]), mp.mpf(t[5])  # link i ends at mass i
n = len(mass)
pf, ps = [], []
for line in open(psdpath):
    t = line.split()
    try:
        pf.append(mp.mpf(t[0]))
        ps.append(mp.mpf(t[1]))
    except (ValueError, IndexError):
        continue


def psd(f):
    for i in range(len(pf) - 1):
        if pf[i] <= f <= pf[i + 1]:
            a = mp.log(ps[i + 1] / ps[i]) / mp.log(pf[i + 1] / pf[i])
            return ps[i] * (f / pf[i]) ** a
    return mp.mpf(0)


def solve(w):
    """z for a unit force on m0: the tridiagonal system, eliminated from
    the free end (m(n-1)) towards m0."""
    z = [k[i] + 1j * w * c[i] for i in range(n)]  # link impedances
    # d[i] = diagonal after eliminating masses above i; ratio r[i] = z_i / d_i
    d = [None] * n
    for i in range(n - 1, -1, -1):
        di = -w * w * mass[i] + z[i] + (z[i + 1] if i + 1 < n else 0)
        if i + 1 < n:
            di -= z[i + 1] ** 2 / d[i + 1]
        d[i] = di
    x = [None] * n
    x[0] = 1 / d[0]
    for i in range(1, n):
        x[i] = z[i] * x[i - 1] / d[i]
    return x


outs = [int(o[1:]) for o in sys.argv[4:]]
cache = {}


def integrand(u):
    if u not in cache:
        f = mp.exp(u)
        w = 2 * mp.pi * f
        x = solve(w)
        s = psd(f) * f
        cache[u] = [abs(x[o] * (1j * w) ** power) ** 2 * s for o in outs]
    return cache[u]


lo, hi = mp.log(pf[0]), mp.log(pf[-1])
grid = [lo + (hi - lo) * i / 3000 for i in range(3001)]
vals = [integrand(u) for u in grid]
bp = set([mp.log(f) for f in pf])
for i in range(1, len(grid) - 1):
    for j in range(len(outs)):
        if vals[i][j] >= vals[i - 1][j] and vals[i][j] >= vals[i + 1][j]:
            bp.update([grid[i - 1], grid[i], grid[i + 1]])
bp = sorted(bp)
for j, o in enumerate(outs):
    ms = mp.quad(lambda u: integrand(u)[j], bp)
    print('m%d' % o, mp.nstr(mp.sqrt(ms), 15))
