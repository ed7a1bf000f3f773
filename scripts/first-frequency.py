#!/usr/bin/env python3
"""First sloshing frequency of one column of a ukiyane-post CSV.

Takes the samples with t0 <= t <= t1 (default t > 3 s: after the burst of
scenes/records/burst-0.82hz.csv), removes a least-squares line, applies a Hann
window over the segment and finds the peak of |X(f)|, the windowed discrete-time
Fourier transform, on a 0.0005 Hz grid between fmin and fmax (default 0.5 and
1.2 Hz), then refines it by golden-section search to 1e-8 Hz.  Prints the
frequency in Hz, and as a rough check the mean frequency between the first and
last upward zero crossings.  No dependencies beyond python3.

Example:
    python3 scripts/first-frequency.py out/slab-plate/wave_heights.csv under

On a pure sine sampled every 0.02 s over 3-10 s the peak is within 0.03 % of
the true frequency, also with a 20 % third-mode (1.5 Hz) component added.
"""
import argparse
import csv
import math
import sys


def load(path, column):
    with open(path) as f:
        rows = csv.reader(line for line in f if not line.startswith("#"))
        # ukiyane-post heads its columns "name (unit)": match the name with or without it
        head = [h.split(" (")[0] for h in next(rows)]
        if column.split(" (")[0] not in head:
            sys.exit(f"{path}: no column {column!r} (columns: {', '.join(head[1:])})")
        j = head.index(column.split(" (")[0])
        t, x = [], []
        for row in rows:
            t.append(float(row[0]))
            x.append(float(row[j]))
    return t, x


def power(t, y, f):
    w = 2.0 * math.pi * f
    c = sum(yi * math.cos(w * ti) for ti, yi in zip(t, y))
    s = sum(yi * math.sin(w * ti) for ti, yi in zip(t, y))
    return c * c + s * s


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("csv", help="a CSV with t in the first column (wave_heights.csv, roof_displacement.csv)")
    p.add_argument("column", help="the column to analyse, e.g. a probe name")
    p.add_argument("--t0", type=float, default=3.0, help="start of the segment in s (default 3)")
    p.add_argument("--t1", type=float, default=math.inf, help="end of the segment in s (default: the last sample)")
    p.add_argument("--fmin", type=float, default=0.5, help="lowest frequency searched in Hz (default 0.5)")
    p.add_argument("--fmax", type=float, default=1.2, help="highest frequency searched in Hz (default 1.2)")
    a = p.parse_args(argv)

    t, x = load(a.csv, a.column)
    seg = [(ti, xi) for ti, xi in zip(t, x) if a.t0 <= ti <= a.t1]
    if len(seg) < 8:
        sys.exit(f"{a.csv}: only {len(seg)} samples between {a.t0} and {a.t1} s")
    t = [s[0] for s in seg]
    x = [s[1] for s in seg]
    n = len(t)
    tm, xm = sum(t) / n, sum(x) / n
    slope = sum((ti - tm) * (xi - xm) for ti, xi in zip(t, x)) / sum((ti - tm) ** 2 for ti in t)
    x = [xi - xm - slope * (ti - tm) for ti, xi in zip(t, x)]
    span = t[-1] - t[0]
    y = [xi * 0.5 * (1.0 - math.cos(2.0 * math.pi * (ti - t[0]) / span)) for ti, xi in zip(t, x)]

    df = 0.0005
    grid = [a.fmin + k * df for k in range(int(round((a.fmax - a.fmin) / df)) + 1)]
    ps = [power(t, y, f) for f in grid]
    k = max(range(len(grid)), key=ps.__getitem__)
    if k == 0 or k == len(grid) - 1:
        print(f"warning: the peak is at the band edge ({grid[k]:.4f} Hz)", file=sys.stderr)
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    pc, pd = power(t, y, c), power(t, y, d)
    while hi - lo > 1e-8:
        if pc > pd:
            hi, d, pd = d, c, pc
            c = hi - g * (hi - lo)
            pc = power(t, y, c)
        else:
            lo, c, pc = c, d, pd
            d = lo + g * (hi - lo)
            pd = power(t, y, d)
    f = 0.5 * (lo + hi)

    ups = [t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1])
           for i in range(1, n) if x[i - 1] < 0.0 <= x[i]]
    fz = (len(ups) - 1) / (ups[-1] - ups[0]) if len(ups) > 1 else math.nan
    print(f"{f:.5f} Hz  ({a.column}, {n} samples {t[0]:g}-{t[-1]:g} s, max |x| {max(map(abs, x)):.3e};"
          f" zero crossings {fz:.4f} Hz over {max(len(ups) - 1, 0)} periods)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
