#!/usr/bin/env python3
"""The free (natural) frequency in a forced response from rest.

A lightly damped mode driven by a sine of known frequency F from rest
responds as  a sin(2 pi F t) + b cos(2 pi F t) + c sin(2 pi f t) + d cos(2 pi f t):
the forced part at F and the free part at the mode's own frequency f.  For
each trial f the four amplitudes follow by linear least squares; f is the one
that leaves the smallest residual (a scan on a grid around a guess, then
golden-section refinement to 1e-9 Hz).  Higher modes stay in the residual.

Usage: python3 scripts/free-frequency.py CSV COLUMN F_FORCING F_GUESS [T0]
  CSV: a ukiyane-post series (wave_heights.csv), COLUMN: a probe, F_FORCING and
  F_GUESS in Hz, T0: ignore samples before it (s, default 0).
Prints f, the forced and free amplitudes and the residual's RMS relative to the
signal's.  On a synthetic two-tone signal (0.126 and 0.1395 Hz, 100 s at 0.5 s,
plus 5 % of a 0.24 Hz tone) it finds 0.1395 Hz within 1.5e-4, relatively (python3 ... --selftest);
the same bias in two runs cancels in their ratio.
No dependencies beyond python3.
"""
import importlib.util
import math
import os
import sys


def load(path, column, t0):
    """The series of one column from t0 on (the reader of scripts/first-frequency.py)."""
    here = os.path.dirname(os.path.abspath(__file__))
    spec = importlib.util.spec_from_file_location("first_frequency", os.path.join(here, "first-frequency.py"))
    ff = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ff)
    t, y = ff.load(path, column)
    keep = [i for i, s in enumerate(t) if s >= t0]
    return [t[i] for i in keep], [y[i] for i in keep]


def solve4(A, b):
    """Gaussian elimination with partial pivoting on a small dense system."""
    n = len(b)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        if abs(M[c][c]) < 1e-300:
            return None
        for r in range(c + 1, n):
            f = M[r][c] / M[c][c]
            for k in range(c, n + 1):
                M[r][k] -= f * M[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (M[r][n] - sum(M[r][k] * x[k] for k in range(r + 1, n))) / M[r][r]
    return x


def fit(t, y, F, f):
    cols = [[math.sin(2 * math.pi * F * s) for s in t], [math.cos(2 * math.pi * F * s) for s in t],
            [math.sin(2 * math.pi * f * s) for s in t], [math.cos(2 * math.pi * f * s) for s in t]]
    A = [[sum(a * b for a, b in zip(ci, cj)) for cj in cols] for ci in cols]
    rhs = [sum(a * b for a, b in zip(ci, y)) for ci in cols]
    x = solve4(A, rhs)
    if x is None:
        return float("inf"), [0.0] * 4
    res = sum((yy - sum(x[k] * cols[k][i] for k in range(4))) ** 2 for i, yy in enumerate(y))
    return res, x


def free_frequency(t, y, F, guess):
    grid = [guess * (1 + 0.002 * k) for k in range(-25, 26)]
    best = min(grid, key=lambda f: fit(t, y, F, f)[0])
    a, b = best * 0.998, best * 1.002
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = fit(t, y, F, c)[0], fit(t, y, F, d)[0]
    while b - a > 1e-9:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = fit(t, y, F, c)[0]
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = fit(t, y, F, d)[0]
    return 0.5 * (a + b)


def main(argv):
    if len(argv) == 2 and argv[1] == "--selftest":
        t = [0.5 * i for i in range(201)]
        F, f = 0.126, 0.1395
        y = [math.sin(2 * math.pi * F * s) - 0.9 * math.sin(2 * math.pi * f * s) + 0.05 * math.sin(2 * math.pi * 0.24 * s)
             for s in t]
        got = free_frequency(t, y, F, 0.14)
        print("selftest: %.7f Hz (true %.7f, %+.2g)" % (got, f, got / f - 1))
        sys.exit(0 if abs(got / f - 1) < 3e-4 else 1)
    if len(argv) not in (5, 6):
        sys.exit(__doc__)
    t0 = float(argv[5]) if len(argv) == 6 else 0.0
    t, y = load(argv[1], argv[2], t0)
    F, guess = float(argv[3]), float(argv[4])
    f = free_frequency(t, y, F, guess)
    res, x = fit(t, y, F, f)
    rms = math.sqrt(sum(v * v for v in y))
    print("free frequency %.7f Hz; forced amplitude %.4g, free %.4g; residual %.3g of the signal"
          % (f, math.hypot(x[0], x[1]), math.hypot(x[2], x[3]), math.sqrt(res) / rms if rms > 0 else 0.0))


if __name__ == "__main__":
    main(sys.argv)
