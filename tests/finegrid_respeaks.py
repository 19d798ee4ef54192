#!/usr/bin/env python3
"""finegrid_respeaks.py TFGEN MODEL FMIN FMAX POINTS: checks tfgen --response-peaks
transmissibility against an independent search of its --response table.

As tests/finegrid_peaks.py for --peaks: the oracle is the --response table on
POINTS log-spaced frequencies from FMIN to FMAX Hz (each value by the sparse
solve, certified, not the peak search's grid or refinement); every local
maximum of a transmissibility's magnitude there above -300 dB is zoomed twice,
each time by a 201-point table between its grid neighbours.  Every such
maximum must be a reported peak to 1e-7 relative in frequency, and every
reported peak above -300 dB one of them (finegrid_peaks.py's zoom and
comparison).  Prints one line; exit 1 on a mismatch.
"""
import math
import subprocess
import sys

from finegrid_peaks import finish, local_max, mismatches, zoom

FLOOR = -300.0


def table(tfgen, model, fmin, fmax, points):
    """Per target, its [(f_hz, dB)] from one --response transmissibility table."""
    cmd = [tfgen, "--model", model, "--response", "transmissibility", "--fmin", repr(fmin),
           "--fmax", repr(fmax), "--points", str(points), "--format", "tsv"]
    rows = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    head = rows[0].split("\t")
    cols = [(i, h[len("transmissibility_"):-len("_mag")]) for i, h in enumerate(head)
            if h.startswith("transmissibility_") and h.endswith("_mag")]
    # An empty cell (a value below a double's range) is no maximum.
    data = [[float(v) if v else math.nan for v in r.split("\t")] for r in rows[1:]]
    return {name: [(r[0], 20.0 * math.log10(r[i]) if r[i] > 0 else math.nan) for r in data]
            for i, name in cols}


def main():
    tfgen, model, fmin, fmax, points = sys.argv[1], sys.argv[2], float(sys.argv[3]), \
        float(sys.argv[4]), int(sys.argv[5])
    cmd = [tfgen, "--model", model, "--response-peaks", "transmissibility", "--fmin", repr(fmin),
           "--fmax", repr(fmax), "--format", "tsv"]
    rows = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    col = {c: i for i, c in enumerate(rows[0].split("\t"))}
    peaks = {}
    for r in rows[1:]:
        f = r.split("\t")
        peaks.setdefault(f[col["target"]], []).append((float(f[col["f_hz"]]),
                                                       float(f[col["mag_db"]])))
    found, bad = 0, []
    for name, tab in table(tfgen, model, fmin, fmax, points).items():
        zoomed = lambda lo, hi, n, name=name: table(tfgen, model, lo, hi, n)[name]
        oracle = [zoom(zoomed, tab, i) for i in local_max(tab) if tab[i][1] > FLOOR]
        rep = [p for p in peaks.get(name, []) if p[1] > FLOOR]
        found += len(oracle)
        bad += mismatches(name, oracle, rep)
    finish(found, bad, FLOOR)


main()
