#!/usr/bin/env python3
"""mp_chainrec.py [--force] N FREQ_HZ...: a pure chain on a moving frame in 60 digits.

The chain is ground -L0- c0 -L1- c1 ... -L(N-1)- c(N-1), link L_i written
'c_i c_(i-1)' (L0 'c0 ground'), the ground's acceleration the input
(tests/cli_drive_sparse.sh writes the model by awk from the formulas of
chain() below).  With s_i = k_i + j w c_i
the link into mass i and D_i the dynamic stiffness that mass i and all beyond
it present at mass i,

    D_(N-1) = -w^2 m_(N-1),
    D_i     = -w^2 m_i + s_(i+1) D_(i+1) / (s_(i+1) + D_(i+1)),

each mass moves z_i = z_(i-1) s_i / (s_i + D_i) (z_(-1) = z_ground, here
1 / (j w)^2 per unit acceleration).  So, with no subtraction anywhere:

    c_i           z_i
    rel:c_i:c_h   z_i - z_h = -z_h D_i / (s_i + D_i)   (h = i - 1)
    link:L_i      s_i (z_i - z_h) = -z_h s_i D_i / (s_i + D_i)
    reaction      s_0 (z_g - z_0) = z_g s_0 D_0 / (s_0 + D_0)

An independent method from tfgen's (a recursion, not a matrix solve); it
prints 'OUTPUT FREQ_HZ MAG_DB PHASE_DEG' for c0, c5, rel:c5:c4, link:L5,
reaction and c(N-1) at each frequency.  With --force the frame is fixed and
a unit force acts on c0 instead: z_0 = 1 / (s_0 + D_0), the same recursion
beyond, and the reaction (the force itself) is left out.
"""
import sys

import mpmath as mp

mp.mp.dps = 60


def chain(n):
    """The masses and links of the chain (the same formulas as the test's awk)."""
    m = [mp.mpf(1) + mp.mpf((i * 37) % 101) / 97 for i in range(n)]
    k = [mp.mpf(5000) + mp.mpf((i * 53) % 89) * 31 for i in range(n)]
    c = [mp.mpf(3) + mp.mpf((i * 29) % 83) / 41 for i in range(n)]
    return m, k, c


def main():
    args = sys.argv[1:]
    force = args[0] == "--force"
    if force:
        args = args[1:]
    n = int(args[0])
    m, k, c = chain(n)
    for f in args[1:]:
        w = 2 * mp.pi * mp.mpf(f)
        s = [k[i] + 1j * w * c[i] for i in range(n)]
        d = [None] * n
        d[n - 1] = -w**2 * m[n - 1]
        for i in range(n - 2, -1, -1):
            d[i] = -w**2 * m[i] + s[i + 1] * d[i + 1] / (s[i + 1] + d[i + 1])
        zg = 1 / (1j * w) ** 2
        z = [None] * n
        prev = zg
        for i in range(n):
            z[i] = prev * s[i] / (s[i] + d[i])
            prev = z[i]
            if force and i == 0:
                z[0] = 1 / (s[0] + d[0])
                prev = z[0]
        out = [
            ("c0", z[0]),
            ("c5", z[5]),
            ("rel:c5:c4", -z[4] * d[5] / (s[5] + d[5])),
            ("link:L5", -z[4] * s[5] * d[5] / (s[5] + d[5])),
            ("reaction", zg * s[0] * d[0] / (s[0] + d[0])),
            ("c%d" % (n - 1), z[n - 1]),
        ]
        for name, v in out:
            if force and name == "reaction":
                continue
            print(name, f, mp.nstr(20 * mp.log10(abs(v)), 15), mp.nstr(mp.degrees(mp.arg(v)), 15))


main()
