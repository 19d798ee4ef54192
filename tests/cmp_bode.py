#!/usr/bin/env python3
"""cmp_bode.py TABLE REFERENCE [TOL [solve-tiny]]: a --bode table (tsv) against an oracle's values.

TABLE is tfgen's table: a header line (freq_hz, then NAME_mag_db and
NAME_phase_deg for each output, 'rel:' and 'link:' written 'rel_' and
'link_') and one row per frequency.  REFERENCE holds lines
'OUTPUT FREQ_HZ MAG_DB PHASE_DEG ...' (tests/mp_sparse.py, tests/mp_drive.py),
other lines ignored.  Every cell that has a reference value must agree to
TOL relative (default 1e-9), measured as |H - H_ref| / |H_ref| from the
gain and the phase modulo 360 degrees; an empty cell passes only where the
reference is below DBL_MIN (2.2250738585072014e-308, -6153.06 dB), the
cells tfgen may leave empty, and a reference value below it must not be
printed.  With solve-tiny, an empty cell passes whatever its reference: a
velocity or acceleration whose solved displacement is below DBL_MIN (the
cells tfgen leaves out though their value is in range) is counted as
'empty N'.  Prints 'compared N worst E' and one line per failure; exits 1 on
any failure or when nothing was compared.
"""
import math
import sys

DBL_MIN_DB = 20 * math.log10(2.2250738585072014e-308)


def main():
    table, reference = sys.argv[1], sys.argv[2]
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-9
    solve_tiny = len(sys.argv) > 4 and sys.argv[4] == "solve-tiny"
    with open(table, encoding="utf-8") as fh:
        rows = [line.rstrip("\n").split("\t") for line in fh if not line.startswith("#")]
    header, rows = rows[0], rows[1:]
    ref = {}
    with open(reference, encoding="utf-8") as fh:
        for line in fh:
            p = line.split()
            if len(p) >= 4 and p[0] != "residual":
                ref[(p[0].replace(":", "_"), float(p[1]))] = (float(p[2]), float(p[3]))
    count, worst, bad, empty = 0, 0.0, [], 0
    for row in rows:
        f = float(row[0])
        for col in range(1, len(header), 2):
            name = header[col][: -len("_mag_db")]
            key = next((k for k in ref if k[0] == name and abs(k[1] - f) <= 1e-12 * f), None)
            if key is None:
                continue
            db, ph = ref[key]
            if row[col] == "":
                empty += 1
                if db >= DBL_MIN_DB and not solve_tiny:
                    bad.append("%s at %.17g Hz: empty, the reference %.17g dB" % (name, f, db))
                continue
            if db < DBL_MIN_DB:
                bad.append("%s at %.17g Hz: printed below DBL_MIN (%.17g dB)" % (name, f, db))
                continue
            count += 1
            dm = abs(math.expm1((float(row[col]) - db) * math.log(10) / 20))
            dp = abs((float(row[col + 1]) - ph + 180) % 360 - 180) * math.pi / 180
            err = math.hypot(dm, dp)
            worst = max(worst, err)
            if err > tol:
                bad.append("%s at %.17g Hz: %s dB %s deg, the reference %.17g dB %.17g deg "
                           "(%.3g relative)" % (name, f, row[col], row[col + 1], db, ph, err))
    print("compared %d worst %.3g empty %d" % (count, worst, empty))
    for line in bad:
        print("  " + line)
    sys.exit(1 if bad or count == 0 else 0)


main()
