#!/usr/bin/env python3
"""Write a Hann-windowed sine burst as an excitation table for scenes.

    a(t) = A sin(2 pi f t) * 0.5 (1 - cos(2 pi t / T)),  0 <= t <= T = cycles / f

and a = 0 after T (the table's last row is t = T, a = 0; scenes read
`excitation: {type: table, file: F}` as zero after the last sample).
Two columns, t (s) and a (m/s^2), comma separated, `#` comments
(docs/scenes.md, excitation).  No dependencies beyond python3.

Example (the slab scenes' file):
    python3 scripts/burst.py --frequency 0.82 --amplitude 0.05 --cycles 2 \
        --step 0.01 -o scenes/records/burst-0.82hz.csv
"""
import argparse
import math
import sys

from table_file import write_lines


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--frequency", type=float, required=True, help="carrier frequency f in Hz")
    p.add_argument("--amplitude", type=float, required=True, help="peak amplitude A in m/s^2")
    p.add_argument("--cycles", type=float, default=2.0, help="cycles under the window (default 2)")
    p.add_argument("--step", type=float, default=0.01, help="sample spacing in s (default 0.01)")
    p.add_argument("-o", "--output", default="-", help="output file (default stdout)")
    a = p.parse_args(argv)
    if not (a.frequency > 0 and a.cycles > 0 and a.step > 0):
        p.error("frequency, cycles and step must be positive")
    duration = a.cycles / a.frequency
    n = int(math.ceil(duration / a.step - 1e-9))
    lines = [
        "# Hann-windowed sine burst (scripts/burst.py): "
        f"A = {a.amplitude:g} m/s^2, f = {a.frequency:g} Hz, {a.cycles:g} cycles, T = {duration:.6f} s",
        f"# a(t) = A sin(2 pi f t) 0.5 (1 - cos(2 pi t / T)) for t <= T, 0 after; step {a.step:g} s",
        "# t (s), a (m/s^2)",
    ]
    for i in range(n + 1):
        t = min(i * a.step, duration)
        w = 0.5 * (1.0 - math.cos(2.0 * math.pi * t / duration))
        v = a.amplitude * math.sin(2.0 * math.pi * a.frequency * t) * w
        if i == n:
            v = 0.0  # t = T: the window closes
        lines.append(f"{t:.6f}, {v:.9e}")
    write_lines(a.output, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
