#!/usr/bin/env python3
"""mp_response.py: the frequency response of a tfgen model in 50-digit arithmetic.

An oracle for tests/cli_extreme.sh, written from the netlist format alone
(doc: include/tfgen/model.h), sharing no code with tfgen.  It assembles the
mass, damping and stiffness matrices from the model file's `units`, `mass`,
`link`, `force` and `output` lines and solves

    (K - w^2 M + j w B) z = f

with mpmath at 50 significant digits (MPDPS in the environment sets
another number) for each frequency, so the result is
exact to far beyond the 1e-9 that the tests ask of tfgen, at any frequency
(no state space, no roots, no rigid-body special case).

usage: mp_response.py MODEL {disp,vel,acc} FREQ_HZ...
       mp_response.py MODEL response FREQ_HZ...
       mp_response.py MODEL {disp,vel,acc} --peak OUTPUT FREQ_HZ [OUTPUT FREQ_HZ...]

The first form prints one line per output mass and frequency:
    OUTPUT FREQ_HZ MAG_DB PHASE_DEG LOW_ORDER HIGH_ORDER
where PHASE_DEG is in (-180, 180], and LOW_ORDER and HIGH_ORDER are the
integers n with |H| ~ w^-n for w -> 0 and w -> infinity (from the
50-digit slope between 1e-12 and 1e-11 Hz, and 1e20 and 1e21 Hz), for the
quantity asked for: they fix the phase's low- and high-frequency asymptotes
(-90 n degrees).

The second prints, per frequency, the response functions of ISO 5982 from
their definitions (F the force on the force mass f, H_j = z_j / F):
apparent mass M = -1 / (w^2 H_f), body apparent mass M - m_f + g_f / w^2
(g_f = k + j w c of the force mass's links to ground), impedance
1 / (j w H_f) and the transmissibility H_j / H_f of each output mass:
    NAME FREQ_HZ MAG PHASE_DEG RE IM

The third refines the maximum of |H| of each OUTPUT nearest its FREQ_HZ (a
root of d ln|H| / d ln w by the secant method on the 50-digit derivative)
and prints
    OUTPUT FREQ_HZ PEAK_FREQ_HZ PEAK_MAG_DB
"""
import os
import sys

import mpmath as mp

# MPDPS in the environment sets another number of digits.
mp.mp.dps = int(os.environ.get("MPDPS", "50"))


def parse(path):
    scale = mp.mpf(1)
    masses, links, force, outputs = [], [], None, []
    with open(path, encoding="utf-8") as fh:
        for raw in fh:
            line = raw.split("#", 1)[0].split()
            if not line:
                continue
            word, args = line[0], line[1:]
            if word == "units":
                scale = mp.mpf(1) if args[0] == "si" else mp.mpf(args[1])
            elif word == "mass":
                masses.append((args[0], mp.mpf(args[1])))
            elif word == "link":
                links.append((args[1], args[2], mp.mpf(args[3]), mp.mpf(args[4])))
            elif word == "force":
                force = args[0]
            elif word == "output":
                outputs = args
            else:
                raise SystemExit("mp_response.py: unknown directive " + word)
    index = {name: i for i, (name, _) in enumerate(masses)}
    n = len(masses)
    m = mp.zeros(n, n)
    b = mp.zeros(n, n)
    k = mp.zeros(n, n)
    for i, (_, kg) in enumerate(masses):
        m[i, i] = kg
    for a, c, kk, cc in links:
        for mat, v in ((k, kk * scale), (b, cc * scale)):
            i = index[a]
            mat[i, i] += v
            if c != "ground":
                j = index[c]
                mat[j, j] += v
                mat[i, j] -= v
                mat[j, i] -= v
    return m, b, k, index, index[force], outputs


def response(model, f_hz, quantity):
    m, b, k, index, force, outputs = model
    w = 2 * mp.pi * mp.mpf(f_hz)
    n = m.rows
    d = mp.matrix(n, n)
    for i in range(n):
        for j in range(n):
            d[i, j] = k[i, j] - w * w * m[i, j] + 1j * w * b[i, j]
    rhs = mp.matrix(n, 1)
    rhs[force] = 1
    z = mp.lu_solve(d, rhs)
    factor = {"disp": 1, "vel": 1j * w, "acc": -w * w}[quantity]
    return {name: z[index[name]] * factor for name in outputs}


def order(model, quantity, f1, f2):
    h1, h2 = response(model, f1, quantity), response(model, f2, quantity)
    return {
        name: int(mp.nint(-mp.log(abs(h2[name]) / abs(h1[name])) / mp.log(f2 / f1)))
        for name in h1
    }


def functions(model, f_hz):
    m, b, k, index, force, outputs = model
    w = 2 * mp.pi * mp.mpf(f_hz)
    h = response(model, f_hz, "disp")
    hf = response((m, b, k, index, force, [name_of(index, force)]), f_hz, "disp")
    hf = hf[name_of(index, force)]
    am = -1 / (w * w * hf)
    # The force mass's links to ground: the diagonal of K and B minus its links to masses.
    gk = sum(k[force, j] for j in range(m.rows))
    gc = sum(b[force, j] for j in range(m.rows))
    g = gk + 1j * w * gc
    out = [("apparent_mass", am), ("body_apparent_mass", am - m[force, force] + g / (w * w)),
           ("impedance", 1 / (1j * w * hf))]
    out += [("transmissibility_" + name, h[name] / hf) for name in outputs]
    return out


def name_of(index, i):
    return next(name for name, j in index.items() if j == i)


def peak(model, quantity, name, f_hz):
    m, b, k, index, force, _ = model
    extra = {"disp": 0, "vel": 1, "acc": 2}[quantity]
    n = m.rows

    def slope(u):
        # d ln|H| / d ln w = w Re(H' / H) with H' = -D^-1 D' D^-1 f, D' = -2 w M + j B.
        w = 2 * mp.pi * mp.exp(u)
        d = mp.matrix(n, n)
        dd = mp.matrix(n, n)
        for i in range(n):
            for j in range(n):
                d[i, j] = k[i, j] - w * w * m[i, j] + 1j * w * b[i, j]
                dd[i, j] = -2 * w * m[i, j] + 1j * b[i, j]
        rhs = mp.matrix(n, 1)
        rhs[force] = 1
        z = mp.lu_solve(d, rhs)
        dz = -mp.lu_solve(d, dd * z)
        return w * mp.re(dz[index[name]] / z[index[name]]) + extra

    u = mp.findroot(slope, mp.log(mp.mpf(f_hz)))
    f = mp.exp(u)
    h = response((m, b, k, index, force, [name]), f, quantity)[name]
    return f, 20 * mp.log10(abs(h))


def main():
    model = parse(sys.argv[1])
    quantity = sys.argv[2]
    if quantity == "response":
        for f in sys.argv[3:]:
            for name, v in functions(model, f):
                print(name, f, mp.nstr(abs(v), 20), mp.nstr(mp.degrees(mp.arg(v)), 20),
                      mp.nstr(mp.re(v), 20), mp.nstr(mp.im(v), 20))
        return
    if sys.argv[3] == "--peak":
        for name, f0 in zip(sys.argv[4::2], sys.argv[5::2]):
            f, db = peak(model, quantity, name, f0)
            print(name, f0, mp.nstr(f, 20), mp.nstr(db, 20))
        return
    low = order(model, quantity, mp.mpf("1e-12"), mp.mpf("1e-11"))
    high = order(model, quantity, mp.mpf("1e20"), mp.mpf("1e21"))
    for f in sys.argv[3:]:
        h = response(model, mp.mpf(f), quantity)
        for name, v in h.items():
            db = 20 * mp.log10(abs(v))
            ph = mp.degrees(mp.arg(v))
            print(name, f, mp.nstr(db, 20), mp.nstr(ph, 20), low[name], high[name])


if __name__ == "__main__":
    main()
