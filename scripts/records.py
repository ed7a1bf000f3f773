#!/usr/bin/env python3
"""Write the example earthquake records: one synthetic record per file format.

What they are: SYNTHETIC ground accelerations made by scripts/long-period.py's
generator (body waves, then a dispersed 3.5-12 s surface-wave train; its
docstring says how), not recorded motions.  Two horizontal components with
different seeds, each 60 s long, written in the formats ukiyane reads
(docs/formats.md, "Earthquake records"):

  scenes/records/synthetic-ew.knet  K-NET / KiK-net ASCII: 17 labelled header
      lines, 100 Hz, integer counts 8 a line with the scale factor
      100(gal)/100000 (one count = 0.001 gal); seed 2003; PGA 0.65 m/s^2.
  scenes/records/synthetic-ns.at2   PEER NGA .AT2: 4 header lines
      (NPTS= 3001, DT= .0200 SEC), values in g, E15.7 five a line; seed 2004;
      PGA 0.50 m/s^2.

Both generators' outputs are deterministic (fixed seeds), so running this
again rewrites the same bytes.  scenes/two-component-record.yaml drives a tank
with both (x from the K-NET file, y from the PEER file).

    python3 scripts/records.py            # writes both into scenes/records/
    python3 scripts/records.py -d DIR     # elsewhere
"""
import argparse
import importlib.util
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from table_file import write_lines  # noqa: E402

G = 9.80665  # m/s^2, standard gravity: what the unit g of a PEER file means
DURATION = 60.0  # s


def generator():
    spec = importlib.util.spec_from_file_location("long_period", os.path.join(HERE, "long-period.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.synthesise


def knet_lines(a, dt, direction):
    """a in m/s^2 sampled every dt s -> K-NET ASCII lines (counts of 0.001 gal)."""
    num, den = 100, 100000
    counts = [round(x * 100.0 * den / num) for x in a]  # m/s^2 -> gal -> counts
    peak_gal = max(abs(c) for c in counts) * num / den
    head = [
        ("Origin Time", "2026/01/01 00:00:00"),
        ("Lat.", "42.000"),
        ("Long.", "144.000"),
        ("Depth. (km)", "25"),
        ("Mag.", "8.0"),
        ("Station Code", "SYNTH1"),
        ("Station Lat.", "42.640"),
        ("Station Long.", "141.600"),
        ("Station Height(m)", "5"),
        ("Record Time", "2026/01/01 00:00:30"),
        ("Sampling Freq(Hz)", f"{round(1.0 / dt)}Hz"),
        ("Duration Time(s)", f"{round(len(a) * dt)}"),
        ("Dir.", direction),
        ("Scale Factor", f"{num}(gal)/{den}"),
        ("Max. Acc. (gal)", f"{peak_gal:.3f}"),
        ("Last Correction", "2026/01/01 00:00:30"),
        ("Memo.", "synthetic record written by scripts/records.py, not a recorded motion"),
    ]
    lines = [f"{k:<18}{v}" for k, v in head]
    for i in range(0, len(counts), 8):
        lines.append("".join(f"{c:8d}" for c in counts[i:i + 8]))
    return lines


def fortran_e(x):
    """Fortran E15.7: 0.1234567E-02 (mantissa in [0.1, 1))."""
    if x == 0.0:
        return f"{'0.0000000E+00':>15}"
    m, e = f"{x:.6E}".split("E")  # d.dddddd, exponent: shift to 0.ddddddd
    mant = float(m) / 10.0
    exp = int(e) + 1
    s = f"{abs(mant):.7f}"
    if s.startswith("1."):  # rounding reached 1.0
        s, exp = "0.1000000", exp + 1
    return f"{('-' if x < 0 else '') + s + f'E{exp:+03d}':>15}"


def peer_lines(a, dt):
    """a in m/s^2 sampled every dt s -> PEER NGA .AT2 lines (g)."""
    g = [x / G for x in a]
    lines = [
        "PEER NGA STRONG MOTION DATABASE RECORD",
        "SYNTHETIC RECORD WRITTEN BY scripts/records.py, NOT A RECORDED MOTION, NS",
        "ACCELERATION TIME SERIES IN UNITS OF G",
        f"NPTS= {len(g):7d}, DT= {dt:.4f} SEC".replace("0.", " .", 1),
    ]
    for i in range(0, len(g), 5):
        lines.append("".join(fortran_e(x) for x in g[i:i + 5]))
    return lines


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-d", "--dir", default=os.path.join(HERE, "..", "scenes", "records"),
                   help="output folder (default scenes/records)")
    args = p.parse_args(argv)
    synthesise = generator()
    _, ew = synthesise(DURATION, 0.01, 0.65, 0.80, seed=2003)
    _, ns = synthesise(DURATION, 0.02, 0.50, 0.60, seed=2004)
    write_lines(os.path.join(args.dir, "synthetic-ew.knet"), knet_lines(ew, 0.01, "E-W"))
    write_lines(os.path.join(args.dir, "synthetic-ns.at2"), peer_lines(ns, 0.02))
    return 0


if __name__ == "__main__":
    sys.exit(main())
