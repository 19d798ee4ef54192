#!/usr/bin/env python3
"""finegrid_peaks.py TFGEN MODEL FMIN FMAX POINTS [FLOOR_DB]: checks tfgen --peaks
against an independent search of its Bode table.

The oracle is tfgen --bode (the factored form, or above 120 states the sparse
solve at each grid frequency: not peaks.c's search, its brackets or its
refinement) on POINTS log-spaced frequencies from FMIN to FMAX Hz;
every local maximum of an output's gain there above FLOOR_DB (default -300 dB)
is zoomed twice, each time by a 201-point Bode between its grid neighbours, so
that its frequency is known to about (2/200)^2 of the first spacing.  Every
such maximum must be a reported peak to 1e-7 relative in frequency, and every
reported peak above the floor must be one of them.  Prints one line; exit 1 on
a mismatch.
"""
import math
import subprocess
import sys

REL = 1e-7


def bode_all(tfgen, model, outs, fmin, fmax, points):
    """Per output, its [(f_hz, mag_db)] from one Bode table of all outputs."""
    cmd = [tfgen, "--model", model, "--output", ",".join(outs), "--bode", "--fmin", repr(fmin),
           "--fmax", repr(fmax), "--points", str(points), "--format", "tsv"]
    rows = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    # An empty cell (a gain below a double's range) is no maximum.
    rows = [[float(v) if v else math.nan for v in r.split("\t")] for r in rows[1:]]
    return [[(r[0], r[1 + 2 * k]) for r in rows] for k in range(len(outs))]


def bode(tfgen, model, out, fmin, fmax, points):
    return bode_all(tfgen, model, [out], fmin, fmax, points)[0]


def local_max(tab):
    return [i for i in range(1, len(tab) - 1) if tab[i][1] > tab[i - 1][1] and tab[i][1] >= tab[i + 1][1]]


def zoom(table, tab, i):
    """The maximum near tab[i], zoomed twice; table(lo, hi, n) gives the gain
    [(f_hz, mag_db)] on n log-spaced frequencies from lo to hi Hz."""
    for _ in range(2):
        lo, hi = tab[i - 1][0], tab[i + 1][0]
        tab = table(lo, hi, 201)
        i = max(range(len(tab)), key=lambda r: -math.inf if math.isnan(tab[r][1]) else tab[r][1])
        if i == 0 or i == len(tab) - 1:
            break
    return tab[i]


def mismatches(name, oracle, rep):
    """What differs between the oracle's maxima and the reported peaks of one
    function (each [(f_hz, mag_db)]), to REL in frequency."""
    bad = []
    for f, db in oracle:
        if not any(abs(p[0] - f) <= REL * f for p in rep):
            bad.append("%s: fine-grid maximum at %.10g Hz (%.6g dB) not reported" % (name, f, db))
    for f, db in rep:
        if not any(abs(o[0] - f) <= REL * f for o in oracle):
            bad.append("%s: reported peak at %.10g Hz (%.6g dB) not on the fine grid" % (name, f, db))
    return bad


def finish(found, bad, floor):
    """Prints the one line, and exits 1 on a mismatch."""
    if bad:
        print("%d mismatches: %s" % (len(bad), "; ".join(bad[:5])))
        sys.exit(1)
    print("%d fine-grid maxima above %g dB, every one reported to %g" % (found, floor, REL))


def main():
    tfgen, model, fmin, fmax, points = sys.argv[1], sys.argv[2], float(sys.argv[3]), \
        float(sys.argv[4]), int(sys.argv[5])
    floor = float(sys.argv[6]) if len(sys.argv) > 6 else -300.0
    cmd = [tfgen, "--model", model, "--peaks", "--fmin", repr(fmin), "--fmax", repr(fmax),
           "--format", "tsv"]
    rows = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    peaks = {}
    for r in rows[1:]:
        f = r.split("\t")
        peaks.setdefault(f[0], []).append((float(f[1]), float(f[2])))
    outs = [l.split()[1:] for l in open(model) if l.startswith("output")][0]
    found, bad = 0, []
    for out, tab in zip(outs, bode_all(tfgen, model, outs, fmin, fmax, points)):
        table = lambda lo, hi, n, out=out: bode(tfgen, model, out, lo, hi, n)
        oracle = [zoom(table, tab, i) for i in local_max(tab) if tab[i][1] > floor]
        # The table names rel:A:B rel_A_B and link:NAME link_NAME.
        rep = [p for p in peaks.get(out.replace(":", "_"), []) if p[1] > floor]
        found += len(oracle)
        bad += mismatches(out, oracle, rep)
    finish(found, bad, floor)


if __name__ == "__main__":
    main()
