#!/usr/bin/env python3
"""mp_time.py: a tfgen time table against the matrix exponential, in 30 digits.

An oracle for tests/cli_motion.sh, sharing no code with tfgen.  It assembles
from the model file alone the first-order system of the input (a force on a
mass, or the acceleration of a driven mass or of the frame): the free
masses' velocities and displacements in absolute coordinates and, for a
motion, the driven node's velocity v and displacement z_d (v' = a,
z_d' = v).  The test input is a state too (a step: a constant; a sine:
sin and cos), so the response from rest is exp(F t) x0 at every sample,
computed with mpmath's expm for each time checked.

usage: mp_time.py MODEL INPUT OUTPUTS impulse|step|sine:AMP,HZ|signal:FILE TSV [EVERY [TOL]]
    INPUT: force:MASS, motion:MASS, motion:ground, or - for the model's line
    OUTPUTS: comma-separated as tfgen's --output, or -
    signal:FILE: the two-column input history of --signal, linear between
        samples (its slope a state too, constant over each step); the
        samples must be equally spaced (one exponential)
    TSV: tfgen's table (--format tsv); every quantity column it has is checked
    EVERY: check every EVERY-th sample (default 10)
    TOL: the largest error allowed, relative to each column's peak
        (default 1e-8; 1e-9 for a signal)
Prints the worst error relative to each column's peak; exits 1 above TOL.
"""
import sys

import mpmath as mp

from mp_drive import parse  # the same reading of the netlist

mp.mp.dps = 30


def rows_reader(path):
    with open(path) as fh:
        head = fh.readline().rstrip("\n").split("\t")
        rows = [[mp.mpf(v) for v in line.split("\t")] for line in fh]
    return head, rows


def read_signal(path):
    t, u = [], []
    with open(path) as fh:
        for line in fh:
            f = line.replace(",", " ").split()
            try:
                t.append(mp.mpf(f[0]))
                u.append(mp.mpf(f[1]))
            except (ValueError, IndexError):
                continue  # the header line
    return t, u


def signal(path, A, b, n, table, outputs, value, every, tol):
    """The first-order hold: x' = A x + b u, u linear between samples."""
    head, rows = table
    t, u = read_signal(path)
    h = t[1] - t[0]
    N = n + 2  # x, u, u'
    F = mp.matrix(N, N)
    for i in range(n):
        for j in range(n):
            F[i, j] = A[i, j]
        F[i, n] = b[i]
    F[n, n + 1] = 1
    E = mp.expm(F * h)
    cols = []
    for name in outputs:
        stem = name.replace(":", "_")
        for q, suf in enumerate(("disp", "vel", "acc", "force")):
            if stem + "_" + suf in head:
                cols.append((name, min(q, 2) if suf != "force" else 0, head.index(stem + "_" + suf)))
    assert cols, head
    x = mp.matrix(n, 1)
    peak = [max(abs(r[c]) for r in rows) for (_, _, c) in cols]
    err = [mp.mpf(0)] * len(cols)
    for k in range(len(rows)):
        if k % every == 0:
            xdot = [sum(A[i, j] * x[j] for j in range(n)) + b[i] * u[k] for i in range(n)]
            for i, (name, q, c) in enumerate(cols):
                v = value(name, q, [x[j] for j in range(n)], xdot)
                if v is None:
                    v = u[k]
                err[i] = max(err[i], abs(v - rows[k][c]))
        if k + 1 < len(rows):
            z = mp.matrix(N, 1)
            for i in range(n):
                z[i] = x[i]
            z[n] = u[k]
            z[n + 1] = (u[k + 1] - u[k]) / h
            z = E * z
            for i in range(n):
                x[i] = z[i]
    worst = max(e / p if p > 0 else e for e, p in zip(err, peak))
    print("# worst error relative to each curve's peak: %s" % mp.nstr(worst, 3))
    sys.exit(0 if worst < tol else 1)


def main():
    masses, order, links, inp, outputs = parse(sys.argv[1])
    if sys.argv[2] != "-":
        inp = tuple(sys.argv[2].split(":"))
    if sys.argv[3] != "-":
        outputs = sys.argv[3].split(",")
    test = sys.argv[4]
    every = int(sys.argv[6]) if len(sys.argv) > 6 else 10
    tol = mp.mpf(sys.argv[7]) if len(sys.argv) > 7 else None
    kind, node = inp
    free = [n for n in order if not (kind == "motion" and n == node)]
    # state index of each node's velocity and displacement; None: fixed
    vel, disp = {}, {}
    for i, n in enumerate(free):
        vel[n], disp[n] = 2 * i, 2 * i + 1
    n = 2 * len(free)
    if kind == "motion":
        vel[node], disp[node] = n, n + 1
        n += 2
    A = mp.matrix(n, n)
    b = mp.matrix(n, 1)
    for f in free:
        A[disp[f], vel[f]] = 1
    for (_, p, q, k, c) in links:
        for (u, w) in ((p, q), (q, p)):
            if u not in free:
                continue
            m = masses[u]
            A[vel[u], vel[u]] -= c / m
            A[vel[u], disp[u]] -= k / m
            if w in vel:
                A[vel[u], vel[w]] += c / m
                A[vel[u], disp[w]] += k / m
    if kind == "motion":
        A[disp[node], vel[node]] = 1
        b[vel[node]] = 1
    else:
        b[vel[node]] = 1 / masses[node]

    def motion(x, xdot, name, q):
        """Displacement, velocity or acceleration of a node (0 for a fixed one)."""
        if name not in vel:
            return mp.mpf(0)
        return [x[disp[name]], x[vel[name]], xdot[vel[name]]][q]

    def value(name, q, x, xdot):
        if name == "reaction":
            if kind == "force":
                return None  # the input itself
            total = mp.mpf(0)
            for (_, p, r, k, c) in links:
                if node in (p, r) or (node == "ground" and "ground" in (p, r)):
                    body = r if p == node else p
                    if body == "ground" or body == node:
                        continue
                    total += k * (motion(x, xdot, node, 0) - motion(x, xdot, body, 0)) + c * (
                        motion(x, xdot, node, 1) - motion(x, xdot, body, 1))
            return total
        if name.startswith("link:"):
            for (ln, p, r, k, c) in links:
                if ln == name[5:]:
                    return k * (motion(x, xdot, p, 0) - motion(x, xdot, r, 0)) + c * (
                        motion(x, xdot, p, 1) - motion(x, xdot, r, 1))
        if name.startswith("rel:"):
            _, p, r = name.split(":")
            return motion(x, xdot, p, q) - motion(x, xdot, r, q)
        return motion(x, xdot, name, q)

    if test.startswith("signal:"):
        return signal(test[7:], A, b, n, rows_reader(sys.argv[5]), outputs, value, every,
                      tol if tol is not None else mp.mpf("1e-9"))
    # the test input as states
    amp, hz = mp.mpf(1), mp.mpf(0)
    extra = 0 if test == "impulse" else 1 if test == "step" else 2
    if test.startswith("sine:"):
        amp, hz = [mp.mpf(v) for v in test[5:].split(",")]
    N = n + extra
    F = mp.matrix(N, N)
    x0 = mp.matrix(N, 1)
    for i in range(n):
        for j in range(n):
            F[i, j] = A[i, j]
    if extra == 0:
        for i in range(n):
            x0[i] = b[i]
    else:
        for i in range(n):
            F[i, n] = amp * b[i]
        if extra == 1:
            x0[n] = 1
        else:
            w = 2 * mp.pi * hz
            F[n, n + 1] = w
            F[n + 1, n] = -w
            x0[n + 1] = 1

    with open(sys.argv[5]) as fh:
        head = fh.readline().rstrip("\n").split("\t")
        rows = [[mp.mpf(v) for v in line.split("\t")] for line in fh]
    cols = []
    for name in outputs:
        stem = name.replace(":", "_")
        if name == "reaction" or name.startswith("link:"):
            cols.append((name, 0, head.index(stem + "_force")))
        else:
            for q, suf in enumerate(("disp", "vel", "acc")):
                if stem + "_" + suf in head:
                    cols.append((name, q, head.index(stem + "_" + suf)))
    assert cols, head
    peak = [max(abs(r[c]) for r in rows) for (_, _, c) in cols]
    err = [mp.mpf(0)] * len(cols)
    for r in rows[::every]:
        z = mp.expm(F * r[0]) * x0
        x = [z[i] for i in range(n)]
        u = z[n] * amp if extra else mp.mpf(0)
        xdot = [sum(A[i, j] * x[j] for j in range(n)) + b[i] * u for i in range(n)]
        for i, (name, q, c) in enumerate(cols):
            v = value(name, q, x, xdot)
            if v is None:
                v = u
            err[i] = max(err[i], abs(v - r[c]))
    worst = max(e / p if p > 0 else e for e, p in zip(err, peak))
    print("# worst error relative to each curve's peak: %s" % mp.nstr(worst, 3))
    sys.exit(0 if worst < (tol if tol is not None else mp.mpf("1e-8")) else 1)


if __name__ == "__main__":
    main()
