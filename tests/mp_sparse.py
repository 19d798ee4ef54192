#!/usr/bin/env python3
"""mp_sparse.py: any input and output of a large tfgen model, by sparse elimination in mpmath.

An oracle for tests/cli_audit_large.sh, written from the netlist format
alone (doc/tfgen.5), sharing no code with tfgen and none of its method
(tfgen factors the second-order matrix in double with KLU and refines).
Like tests/mp_drive.py it prescribes the driven node's displacement in
absolute coordinates (z_d = 1 / (j w)^2 per unit input acceleration, 0 for
a force input, the ground at rest unless it is driven) and solves

    sum over its links of (k + j w c) (z_i - z_other) - w^2 m_i z_i = f_i

for the free masses, but by Gaussian elimination on the sparse matrix in
mpmath (MPDPS digits, default 30, an unbounded exponent, so a far end of
1e-30000 is a number here), eliminating a node of least degree first (a
leaf of a tree first: no fill), so 100,000 masses take seconds a
frequency, not a dense solve's hours.  No pivoting: the eliminated
diagonals are dynamic stiffnesses of subtrees, and the result is checked
by its residual, computed again in mpmath and printed to stderr as the
largest |r_i| / (sum_j |a_ij z_j| + |f_i|) (a failed elimination shows
there, not as a quiet error).

usage: mp_sparse.py MODEL INPUT OUTPUTS {disp,vel,acc} FREQ_HZ...
       mp_sparse.py MODEL force:MASS response OUTPUTS FREQ_HZ...
    INPUT: force:MASS, motion:MASS, motion:ground, or - for the model's line
    OUTPUTS: comma-separated MASS, rel:A:B, link:NAME, reaction; - for the
    model's line
The first form prints 'OUTPUT FREQ_HZ MAG_DB PHASE_DEG RE IM' per output and
frequency (as tests/mp_drive.py); the second the response functions of a
force input (apparent_mass, body_apparent_mass, impedance and
transmissibility_MASS for each output mass) as 'NAME FREQ_HZ MAG_DB
PHASE_DEG RE IM'.
"""
import heapq
import os
import sys

import mpmath as mp

# The netlist, and an output's value from the node displacements, as the
# drive oracle has them.
from mp_drive import output_value, parse

mp.mp.dps = int(os.environ.get("MPDPS", "30"))


def assemble(masses, order, links, inp, s):
    """The free masses' rows {i: {j: a_ij}} and right-hand side, and the fixed nodes."""
    kind, node = inp
    fixed = {"ground": mp.mpf(0)}
    if kind == "motion":
        fixed[node] = 1 / (s * s)
    free = [n for n in order if n not in fixed]
    idx = {n: i for i, n in enumerate(free)}
    rows = [dict() for _ in free]
    rhs = [mp.mpc(0)] * len(free)
    for n in free:
        rows[idx[n]][idx[n]] = s * s * masses[n]
    if kind == "force":
        rhs[idx[node]] += 1
    for (_, p, q, k, c) in links:
        y = k + s * c
        for (u, v) in ((p, q), (q, p)):
            if u not in idx:
                continue
            i = idx[u]
            rows[i][i] = rows[i].get(i, 0) + y
            if v in idx:
                j = idx[v]
                rows[i][j] = rows[i].get(j, 0) - y
            else:
                rhs[i] += y * fixed[v]
    return free, idx, rows, rhs, fixed


def solve_sparse(rows, rhs):
    """z with rows z = rhs: elimination of a least-degree node first, then back substitution."""
    n = len(rows)
    a = [dict(r) for r in rows]
    b = list(rhs)
    done = [False] * n
    heap = [(len(a[i]), i) for i in range(n)]
    heapq.heapify(heap)
    steps = []
    while heap:
        deg, i = heapq.heappop(heap)
        if done[i] or deg != len(a[i]):
            continue
        done[i] = True
        piv = a[i][i]
        nbrs = [j for j in a[i] if j != i]
        # Row i is kept for the back substitution: z_i = (b_i - sum a_ij z_j) / a_ii.
        steps.append((i, piv, [(j, a[i][j]) for j in nbrs], b[i]))
        for j in nbrs:
            f = a[j].pop(i) / piv
            for k in nbrs:
                a[j][k] = a[j].get(k, 0) - f * a[i][k]
            b[j] -= f * b[i]
            heapq.heappush(heap, (len(a[j]), j))
    z = [None] * n
    for i, piv, row, bi in reversed(steps):
        acc = bi
        for j, v in row:
            acc -= v * z[j]
        z[i] = acc / piv
    worst = mp.mpf(0)
    for i, r in enumerate(rows):
        res, size = rhs[i], abs(rhs[i])
        for j, v in r.items():
            res -= v * z[j]
            size += abs(v * z[j])
        if size != 0:
            worst = max(worst, abs(res) / size)
    return z, worst


def show(name, f, v):
    print(name, f, mp.nstr(20 * mp.log10(abs(v)), 25), mp.nstr(mp.degrees(mp.arg(v)), 25),
          mp.nstr(mp.re(v), 25), mp.nstr(mp.im(v), 25))


def main():
    if len(sys.argv) < 5:
        raise SystemExit(__doc__)
    masses, order, links, inp, outputs = parse(sys.argv[1])
    if sys.argv[2] != "-":
        inp = tuple(sys.argv[2].split(":"))
    functions = sys.argv[3] == "response"
    args = sys.argv[4:] if functions else sys.argv[5:]
    if (sys.argv[4] if functions else sys.argv[3]) != "-":
        outputs = (sys.argv[4] if functions else sys.argv[3]).split(",")
    if functions:
        args = sys.argv[5:]
    q = 0 if functions else {"disp": 0, "vel": 1, "acc": 2}[sys.argv[4]]
    for f in args:
        w = 2 * mp.pi * mp.mpf(f)
        s = mp.mpc(0, w)
        free, idx, rows, rhs, fixed = assemble(masses, order, links, inp, s)
        zf, worst = solve_sparse(rows, rhs)
        print("residual", f, mp.nstr(worst, 3), file=sys.stderr)
        z = dict(fixed)
        for n in free:
            z[n] = zf[idx[n]]
        if functions:
            fm = inp[1]
            hf = z[fm]
            am = -1 / (w * w * hf)
            g = sum((k + s * c) for (_, p, r, k, c) in links
                    if (p == fm and r == "ground") or (r == fm and p == "ground"))
            show("apparent_mass", f, am)
            show("body_apparent_mass", f, am - masses[fm] + g / (w * w))
            show("impedance", f, 1 / (s * hf))
            for name in outputs:
                show("transmissibility_" + name, f, z[name] / hf)
            continue
        for name in outputs:
            force = name == "reaction" or name.startswith("link:")
            show(name, f, output_value(name, z, s, 0 if force else q, links, inp))


if __name__ == "__main__":
    main()
