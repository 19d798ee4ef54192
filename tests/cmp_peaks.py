#!/usr/bin/env python3
"""cmp_peaks.py NEWDIR KEYS NUMS REF...: compares each reference peak table
REF (tsv) with the table of the same name in NEWDIR, printing "NAME ok" or
"NAME why" a line.  The headers and the number of rows must agree; in every
row the KEYS columns (comma-separated names; those a table lacks are left
out) must be equal and the NUMS columns within 1e-9 relative.  Used by
tests/cli_peaksref.sh, tests/cli_respeaks.sh and tests/cli_drivepeaks.sh."""
import os
import sys


def rows(path):
    lines = [l.rstrip('\n').split('\t') for l in open(path)]
    return lines[0], lines[1:]


def compare(ref, new, keys, nums):
    hr, want = rows(ref)
    hg, got = rows(new)
    if hr != hg or len(want) != len(got):
        return 'header or number of peaks differs: %d against %d' % (len(got), len(want))
    num = [hr.index(c) for c in nums]
    key = [i for i, c in enumerate(hr) if c in keys]
    for r, g in zip(want, got):
        if [r[i] for i in key] != [g[i] for i in key]:
            return 'row %s became %s' % ([r[i] for i in key], [g[i] for i in key])
        for i in num:
            a, b = float(r[i]), float(g[i])
            if abs(a - b) > 1e-9 * abs(a):
                return '%s %s: want %s, got %s' % ([r[j] for j in key], hr[i], r[i], g[i])
    return 'ok'


def main():
    new, keys, nums = sys.argv[1], sys.argv[2].split(','), sys.argv[3].split(',')
    for ref in sys.argv[4:]:
        name = os.path.basename(ref)
        try:
            why = compare(ref, os.path.join(new, name), keys, nums)
        except (OSError, ValueError, IndexError) as e:
            why = str(e)
        print(name, why)


main()
