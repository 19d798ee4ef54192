#!/usr/bin/env python3
"""branched.py N SEED: a random branched chain of N masses as a tfgen model, on stdout.

Mass i hangs from one of the four masses before it (a branched chain of
depth about N/2.5); masses 0.2 to 20 kg, springs 200 to 20000 N/m
(log-uniform), dampers 0.1 to 20 N s/m; one link to ground at mass 0; N/25
cross links between masses at most 20 apart (small loops).  The force acts
on mass 0; the outputs are m0, m(N/2) and m(N-1).  Python's random module
with an integer seed gives the same file on every platform and version.
"""
import random
import sys


def main():
    n, seed = int(sys.argv[1]), int(sys.argv[2])
    rng = random.Random(seed)
    logu = lambda lo, hi: lo * (hi / lo) ** rng.random()
    out = ["units si"]
    for i in range(n):
        out.append("mass m%d %.6g" % (i, logu(0.2, 20.0)))
    out.append("link g m0 ground %.6g %.6g" % (logu(200.0, 20000.0), rng.uniform(0.1, 20.0)))
    for i in range(1, n):
        j = max(0, i - 1 - rng.randrange(4))
        out.append("link l%d m%d m%d %.6g %.6g" % (i, j, i, logu(200.0, 20000.0),
                                                 rng.uniform(0.1, 20.0)))
    for c in range(n // 25):
        i = rng.randrange(1, n)
        j = max(0, i - 2 - rng.randrange(19))
        out.append("link x%d m%d m%d %.6g %.6g" % (c, j, i, logu(200.0, 20000.0),
                                                 rng.uniform(0.1, 20.0)))
    out.append("force m0")
    # For N = 2 (and 1) m(N/2) is m(N-1) (or m0): each output once, which
    # the netlist requires.
    outs = []
    for i in (0, n // 2, n - 1):
        if "m%d" % i not in outs:
            outs.append("m%d" % i)
    out.append("output " + " ".join(outs))
    print("\n".join(out))


main()
