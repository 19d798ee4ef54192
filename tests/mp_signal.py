#!/usr/bin/env python3
"""mp_signal.py: independent oracles for tfgen's signal, spectrum and weighting reports.

Written from the definitions alone, sharing no code with tfgen, for
tests/cli_signal.sh.  The model is one mass M (kg) on a spring K (N/m) and
a damper C (N s/m) to ground, driven by a force u(t) on the mass:

    M x'' + C x' + K x = u,   acceleration a = (u - C x' - K x) / M,

and W is an ISO 2631-1 weighting (Wb Wc Wd We Wf Wj Wk, or none), the
analog filter of ISO 8041-1 from its parameter table, transcribed here
from the standard:

    H_h = s^2 / (s^2 + s w1/Q1 + w1^2)          Q1 = Q2 = 1/sqrt(2)
    H_l = w2^2 / (s^2 + s w2/Q2 + w2^2)
    H_t = K (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
    H_s = (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2)

usage:
  mp_signal.py curve W F...
      per frequency: F |W| 20log10|W| Re(W) Im(W), 40 digits
  mp_signal.py foh M K C W SIGNAL
      the exact response to the signal file (time, force), linear between
      samples (first-order hold), at every sample: t x a a_w (a_w = a for
      none).  The state space (x, x', the filter's states in controllable
      canonical form from the polynomial coefficients) is advanced by the
      exponential of the augmented matrix [[A h, B h, 0], [0, 0, 1],
      [0, 0, 0]], computed by mpmath at 50 digits for each distinct step.
  mp_signal.py sine M K C W AMP HZ TMAX DT
  mp_signal.py impulse M K C W TMAX DT
      the exact response from rest to the force AMP sin(2 pi HZ t), or to a
      unit impulse at t = 0 (t = 0: the limits t -> 0+, the impulse's own
      term left out), at t = 0, DT, ..., TMAX: t x a a_w.  The sine is made
      by an oscillator (s, c)' = w (c, -s), s(0) = 0, c(0) = 1, in the
      autonomous augmented system; the impulse is the free response from
      x(0+) = B; both propagated by expm(A DT) at 50 digits.
  mp_signal.py psd M K C W PSDFILE
      the mean squares of a and a_w for the PSD file (straight lines on
      log-log axes, zero outside): mpmath quadrature over each piece, split
      at the resonance; prints rms rms_w.
  mp_signal.py metrics TSV T_EXP_H K COL...
      from a time table (tsv with a header line, t_s first): for each named
      column, the ISO 2631-1 values by the trapezoidal rule (rms, peak,
      crest, MTVV: the largest 1 s running r.m.s. over every window end,
      VDV, a8, vdv8), in double precision:
      COL rms peak crest mtvv vdv a8 vdv8
"""
import sys

import mpmath as mp

mp.mp.dps = 50

# ISO 8041-1:2017 Table 3: f1 f2 f3 f4 Q4 f5 Q5 f6 Q6 K (None: at infinity).
TABLE = {
    "Wb": (0.4, 100, 16, 16, 0.55, 2.5, 0.9, 4, 0.95, 1.024),
    "Wc": (0.4, 100, 8, 8, 0.63, None, None, None, None, 1),
    "Wd": (0.4, 100, 2, 2, 0.63, None, None, None, None, 1),
    "We": (0.4, 100, 1, 1, 0.63, None, None, None, None, 1),
    "Wf": (0.08, 0.63, None, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1),
    "Wj": (0.4, 100, None, None, None, 3.75, 0.91, 5.32, 0.91, 1),
    "Wk": (0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1),
}


def mpf(x):
    return mp.mpf(str(x))


def factors(w):
    """The weighting as a list of (numerator, denominator) polynomials in s,
    coefficients in ascending powers."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, k = TABLE[w]
    tp = 2 * mp.pi
    q = 1 / mp.sqrt(2)
    w1, w2 = tp * mpf(f1), tp * mpf(f2)
    out = [([0, 0, 1], [w1 * w1, w1 / q, 1]), ([w2 * w2], [w2 * w2, w2 / q, 1])]
    num = [mpf(k)]
    if f3 is not None:
        num = [mpf(k), mpf(k) / (tp * mpf(f3))]
    if f4 is not None:
        w4 = tp * mpf(f4)
        out.append((num, [1, 1 / (mpf(q4) * w4), 1 / (w4 * w4)]))
    else:
        out.append((num, [1]))
    if f5 is not None:
        w5, w6 = tp * mpf(f5), tp * mpf(f6)
        g = (w5 / w6) ** 2
        out.append(([g, g / (mpf(q5) * w5), g / (w5 * w5)], [1, 1 / (mpf(q6) * w6), 1 / (w6 * w6)]))
    return out


def peval(c, s):
    return sum(ci * s**i for i, ci in enumerate(c))


def weight(w, f):
    if w == "none":
        return mp.mpc(1)
    s = mp.mpc(0, 2 * mp.pi * mpf(f))
    h = mp.mpc(1)
    for n, d in factors(w):
        h *= peval(n, s) / peval(d, s)
    return h


def pmul(a, b):
    r = [mp.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            r[i + j] += x * y
    return r


def filter_ss(w):
    """Controllable canonical form (A, B, C, D) of W (n x n, lists)."""
    num, den = [mp.mpf(1)], [mp.mpf(1)]
    for n, d in factors(w):
        num, den = pmul(num, n), pmul(den, d)
    n = len(den) - 1
    lead = den[n]
    den = [x / lead for x in den]
    num = [x / lead for x in num] + [mp.mpf(0)] * (n + 1 - len(num))
    dd = num[n]
    a = mp.zeros(n, n)
    for i in range(n - 1):
        a[i, i + 1] = 1
    for j in range(n):
        a[n - 1, j] = -den[j]
    b = mp.zeros(n, 1)
    b[n - 1] = 1
    c = mp.zeros(1, n)
    for j in range(n):
        c[0, j] = num[j] - dd * den[j]
    return a, b, c, dd


def system(m, k, c, w):
    """States x, x', filter; outputs x, a, a_w."""
    m, k, c = mpf(m), mpf(k), mpf(c)
    if w == "none":
        fa, fb, fc, fd = mp.zeros(0, 0), mp.zeros(0, 1), mp.zeros(1, 0), mp.mpf(1)
        nf = 0
    else:
        fa, fb, fc, fd = filter_ss(w)
        nf = fa.rows
    n = 2 + nf
    A = mp.zeros(n, n)
    B = mp.zeros(n, 1)
    A[0, 1] = 1
    A[1, 0] = -k / m
    A[1, 1] = -c / m
    B[1] = 1 / m
    ca = [-k / m, -c / m]  # a = ca . (x, x') + u / m
    for i in range(nf):
        A[2 + i, 0] = fb[i] * ca[0]
        A[2 + i, 1] = fb[i] * ca[1]
        for j in range(nf):
            A[2 + i, 2 + j] = fa[i, j]
        B[2 + i] = fb[i] / m
    Cx = [1] + [0] * (n - 1)
    Ca = ca + [0] * nf
    Cw = [fd * ca[0], fd * ca[1]] + [fc[0, j] for j in range(nf)]
    return A, B, (Cx, 0), (Ca, 1 / m), (Cw, fd / m)


def out(row, x, u):
    cc, d = row
    return sum(cc[i] * x[i] for i in range(len(cc))) + d * u


def foh(m, k, c, w, path):
    A, B, rx, ra, rw = system(m, k, c, w)
    n = A.rows
    t, u = read2(path)
    x = mp.zeros(n, 1)
    cache = {}
    res = []
    for i in range(len(t)):
        if i > 0:
            h = t[i] - t[i - 1]
            key = mp.nstr(h, 40)
            if key not in cache:
                z = mp.zeros(n + 2, n + 2)
                for p in range(n):
                    for q in range(n):
                        z[p, q] = A[p, q] * h
                    z[p, n] = B[p] * h
                z[n, n + 1] = 1
                e = mp.expm(z)
                cache[key] = e
            e = cache[key]
            xn = mp.zeros(n, 1)
            for p in range(n):
                s = e[p, n] * u[i - 1] + e[p, n + 1] * (u[i] - u[i - 1])
                for q in range(n):
                    s += e[p, q] * x[q]
                xn[p] = s
            x = xn
        res.append((t[i], out(rx, x, u[i]), out(ra, x, u[i]), out(rw, x, u[i])))
    for r in res:
        print(" ".join(mp.nstr(v, 20) for v in r))


def free_response(A, x0, rows, tmax, dt, inputs):
    """x(k dt) = expm(A dt)^k x0 for k = 0 .. N; prints t and each row's
    value, the input at each sample given by inputs(x)."""
    dt = mpf(dt)
    nsteps = int(mp.nint(mpf(tmax) / dt))
    phi = mp.expm(A * dt)
    x = x0
    for k in range(nsteps + 1):
        u = inputs(x)
        print(" ".join(mp.nstr(v, 20) for v in [k * dt] + [out(r, x, u) for r in rows]))
        x = phi * x


def sine(m, k, c, w, amp, hz, tmax, dt):
    A, B, rx, ra, rw = system(m, k, c, w)
    n = A.rows
    om = 2 * mp.pi * mpf(hz)
    big = mp.zeros(n + 2, n + 2)
    for p in range(n):
        for q in range(n):
            big[p, q] = A[p, q]
        big[p, n] = B[p] * mpf(amp)  # u = amp s
    big[n, n + 1] = om
    big[n + 1, n] = -om
    x0 = mp.zeros(n + 2, 1)
    x0[n + 1] = 1
    ext = [(list(r[0]) + [0, 0], r[1]) for r in (rx, ra, rw)]
    free_response(big, x0, ext, tmax, dt, lambda x: mpf(amp) * x[n])


def impulse(m, k, c, w, tmax, dt):
    A, B, rx, ra, rw = system(m, k, c, w)
    free_response(A, B, (rx, ra, rw), tmax, dt, lambda x: 0)


def read2(path):
    xs, ys = [], []
    with open(path) as fp:
        for line in fp:
            f = line.replace(",", " ").split()
            if len(f) < 2:
                continue
            try:
                xs.append(mp.mpf(f[0]))
                ys.append(mp.mpf(f[1]))
            except (ValueError, TypeError):
                continue  # the header
    return xs, ys


def psd(m, k, c, w, path):
    mp.mp.dps = 30
    m, k, c = mpf(m), mpf(k), mpf(c)
    f, s = read2(path)
    fn = mp.sqrt(k / m) / (2 * mp.pi)
    bw = c / (2 * m) / (2 * mp.pi)  # |Re p| / 2 pi

    def h2(fr, weighted):
        om = 2 * mp.pi * fr
        h = -om * om / (k - m * om * om + mp.mpc(0, 1) * c * om)
        if weighted:
            h *= weight(w, fr)
        return abs(h) ** 2

    tot = [mp.mpf(0), mp.mpf(0)]
    for i in range(len(f) - 1):
        alpha = mp.log(s[i + 1] / s[i]) / mp.log(f[i + 1] / f[i])
        pts = [f[i]] + [q for q in (fn - 4 * bw, fn - bw, fn, fn + bw, fn + 4 * bw)
                        if f[i] < q < f[i + 1]] + [f[i + 1]]
        for j, weighted in enumerate((False, True)):
            tot[j] += mp.quad(lambda fr: h2(fr, weighted) * s[i] * (fr / f[i]) ** alpha, pts)
    print(mp.nstr(mp.sqrt(tot[0]), 20), mp.nstr(mp.sqrt(tot[1]), 20))


def curve(w, freqs):
    mp.mp.dps = 40
    for fr in freqs:
        h = weight(w, fr)
        print(fr, mp.nstr(abs(h), 30), mp.nstr(20 * mp.log10(abs(h)), 30), mp.nstr(h.real, 30),
              mp.nstr(h.imag, 30))


def metrics(path, texp, axis, cols):
    import bisect
    import math

    with open(path) as fp:
        head = fp.readline().rstrip("\n").split("\t")
        rows = [[float(v) for v in line.split("\t")] for line in fp if line.strip()]
    t = [r[0] for r in rows]
    T = t[-1] - t[0]
    for name in cols:
        j = head.index(name)
        a = [r[j] for r in rows]
        a2 = [v * v for v in a]
        n = len(a)
        ms = sum((a2[i] + a2[i + 1]) * (t[i + 1] - t[i]) / 2 for i in range(n - 1)) / T
        q = sum((a2[i] ** 2 + a2[i + 1] ** 2) * (t[i + 1] - t[i]) / 2 for i in range(n - 1))
        # The running r.m.s. over 1 s, the largest over every window end
        # t0 with a whole window, a^2 linear between samples: the window
        # integral is piecewise quadratic in t0 with breakpoints at the
        # samples and the samples + 1 s, so its maximum is at a breakpoint
        # or where its slope a^2(t0) - a^2(t0 - 1) changes sign between two.
        cum = [0.0]
        for i in range(n - 1):
            cum.append(cum[-1] + (a2[i] + a2[i + 1]) * (t[i + 1] - t[i]) / 2)

        def seg(x):
            i = min(max(bisect.bisect_right(t, x) - 1, 0), n - 2)
            return i, x - t[i], t[i + 1] - t[i]

        def q_at(x):
            i, d, h = seg(x)
            return a2[i] + (a2[i + 1] - a2[i]) * d / h

        def integral(x):  # from t[0] to x
            i, d, h = seg(x)
            return cum[i] + d * (a2[i] + 0.5 * (a2[i + 1] - a2[i]) * d / h)

        mtvv = float("nan")
        best = -1.0
        lo0 = t[0] + 1.0
        bps = sorted(set([x for x in t if x >= lo0] + [x + 1.0 for x in t if lo0 <= x + 1.0 <= t[-1]]))
        for k, x in enumerate(bps):
            best = max(best, integral(x) - integral(x - 1.0))
            if k + 1 < len(bps):
                x0, x1 = x, bps[k + 1]
                e = 1e-9 * (x1 - x0)  # inside the piece: its own linear slope
                g0 = q_at(x0 + e) - q_at(x0 + e - 1.0)
                g1 = q_at(x1 - e) - q_at(x1 - e - 1.0)
                if g0 > 0 > g1:
                    xs = x0 + e + (x1 - x0 - 2 * e) * g0 / (g0 - g1)
                    best = max(best, integral(xs) - integral(xs - 1.0))
        if best >= 0:
            mtvv = math.sqrt(best / 1.0)
        rms = math.sqrt(ms)
        peak = max(abs(v) for v in a)
        vdv = q**0.25
        a8 = axis * rms * math.sqrt(texp / 8.0)
        vdv8 = axis * vdv * (texp * 3600.0 / T) ** 0.25
        print(name, *("%.17g" % v for v in (rms, peak, peak / rms, mtvv, vdv, a8, vdv8)))


def main(argv):
    if len(argv) >= 3 and argv[1] == "curve":
        curve(argv[2], argv[3:])
    elif len(argv) == 7 and argv[1] == "foh":
        foh(argv[2], argv[3], argv[4], argv[5], argv[6])
    elif len(argv) == 10 and argv[1] == "sine":
        sine(*argv[2:10])
    elif len(argv) == 8 and argv[1] == "impulse":
        impulse(*argv[2:8])
    elif len(argv) == 7 and argv[1] == "psd":
        psd(argv[2], argv[3], argv[4], argv[5], argv[6])
    elif len(argv) >= 6 and argv[1] == "metrics":
        metrics(argv[2], float(argv[3]), float(argv[4]), argv[5:])
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
