#!/usr/bin/env python3
"""Compare two ukiyane-post output folders (roof_displacement.csv, wave_heights.csv).

Usage: compare_series.py A_DIR B_DIR [T_MAX]
Prints one Markdown row per *_dz column and per wave-height probe: the peaks of
A and B over t <= T_MAX, A's peak relative to B's, and the largest |A - B| over
time relative to B's peak.  B is the reference."""
import csv
import sys


def load(path):
    rows = list(csv.reader(open(path)))
    # ukiyane-post heads its columns "name (unit)": the names without the unit
    head, data = [h.split(" (")[0] for h in rows[0]], [[float(v) for v in r] for r in rows[1:]]
    return head, data


def main():
    a_dir, b_dir = sys.argv[1], sys.argv[2]
    t_max = float(sys.argv[3]) if len(sys.argv) > 3 else float("inf")
    for name in ("roof_displacement.csv", "wave_heights.csv"):
        try:
            head, a = load(f"{a_dir}/{name}")
            _, b = load(f"{b_dir}/{name}")
        except FileNotFoundError:
            continue
        a = [r for r in a if r[0] <= t_max + 1e-9]
        b = [r for r in b if r[0] <= t_max + 1e-9]
        for j, col in enumerate(head[1:], start=1):
            if name.startswith("roof") and not col.endswith("_dz"):
                continue
            pa = max(abs(r[j]) for r in a)
            pb = max(abs(r[j]) for r in b)
            diff = max(abs(x[j] - y[j]) for x, y in zip(a, b))
            rel = 100.0 * (pa - pb) / pb if pb > 0 else float("nan")
            print(f"| {col} | {pa:.4g} | {pb:.4g} | {rel:+.2f} % | {100.0 * diff / pb:.2f} % |")


if __name__ == "__main__":
    main()
