#!/usr/bin/env python3
"""mp_poles.py MODEL: the poles of a tfgen model as the eigenvalues of its
state matrix [0 I; -M^-1 K  -M^-1 B] in 800-digit arithmetic (mpmath), one
'RE IM' line each, sorted by modulus, then imaginary part.  M, B and K come
from mp_response.py's reader of the netlist (an oracle that shares no code
with tfgen).  800 digits (MPDPS in the environment sets another number)
resolve a model whose coefficients span 600 orders."""
import os
import sys

import mpmath as mp

from mp_response import parse

mp.mp.dps = int(os.environ.get("MPDPS", "800"))
m, b, k = parse(sys.argv[1])[:3]
n = m.rows
A = mp.zeros(2 * n)
for i in range(n):
    A[i, n + i] = 1
    for j in range(n):
        A[n + i, j] = -k[i, j] / m[i, i]
        A[n + i, n + j] = -b[i, j] / m[i, i]
ev = mp.eig(A, left=False, right=False)
for z in sorted(ev, key=lambda z: (abs(z), mp.im(z))):
    print(mp.nstr(mp.re(z), 20), mp.nstr(mp.im(z), 20))
