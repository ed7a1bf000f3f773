#!/usr/bin/env python3
"""First sloshing frequency of a cylindrical tank with and without its roof,
from linear theory with the roof as a mass that follows the surface.

The roof's particles (positions, radii from a case file's /roof, masses from
the scene's roof.density) load the surface: in the first mode
eta = J1(k r) cos(theta), k = 1.8412 / R, the Rayleigh quotient gives

    omega^2 = g k tanh(k h) / (1 + eps),
    eps = k tanh(k h) / rho * sum_i m_i eta(x_i)^2 / integral eta^2 dA

(the roof's kinetic energy m eta'^2 / 2 next to the liquid's, the potential
unchanged: the roof's weight is carried in the static balance).  A deck's
bending stiffness D adds D k^4 / (rho g) to the restoring force: for a
4.5 mm steel deck on a 40 m tank about 1e-5, left out.  The first mode's
forced response at a ratio s = f / f1 of the roofless frequency then changes
by (1 - s^2) / (1 - (1 + eps) s^2); from rest over a window T the peak also holds the free
part at f1 (docs/linear-roof.md).

Usage: python3 scripts/roofed-frequency.py MESH.h5 R H RHO_LIQUID RHO_ROOF [--window T] [--f1]
Needs h5dump (hdf5-tools).
"""
import argparse
import math
import os
import struct
import subprocess
import sys
import tempfile


def j1(x):
    """Bessel J1 by its power series (|x| < 3 here: converged to 1e-16)."""
    term, s, k = x / 2.0, 0.0, 0
    while abs(term) > 1e-18:
        s += term
        k += 1
        term *= -(x * x / 4.0) / (k * (k + 1))
    return s


def dataset(path, name):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "x.bin")
        subprocess.run(["h5dump", "-d", name, "-b", "LE", "-o", out, path], check=True, stdout=subprocess.DEVNULL)
        raw = open(out, "rb").read()
    return struct.unpack("<%dd" % (len(raw) // 8), raw)


def peak_from_rest(w, W, F, T):
    """Largest |q| over 0..T of q'' + w^2 q = F sin(W t) from rest."""
    A = F / (w * w - W * W)
    return max(abs(A * (math.sin(W * t) - W / w * math.sin(w * t))) for t in (T * i / 200000 for i in range(200001)))


def main():
    ap = argparse.ArgumentParser(description="first sloshing frequency with and without the roof (linear theory)")
    ap.add_argument("mesh", help="case file (ukiyane-mesh output) with /roof")
    ap.add_argument("radius", type=float, help="tank radius R (m)")
    ap.add_argument("depth", type=float, help="liquid depth h (m)")
    ap.add_argument("rho", type=float, help="liquid density (kg/m^3)")
    ap.add_argument("rho_roof", type=float, help="the scene's roof.density (kg/m^3)")
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--window", type=float, default=100.0, help="s of a sine at 0.9 f1 from rest (default 100)")
    ap.add_argument("--f1", action="store_true", help="print only f1 with the roof (Hz)")
    a = ap.parse_args()
    R, h, rho, g = a.radius, a.depth, a.rho, a.gravity
    pos, rad = dataset(a.mesh, "/roof/positions"), dataset(a.mesh, "/roof/radii")
    k = 1.841183781 / R
    th = math.tanh(k * h)
    load, mass = 0.0, 0.0
    for i, r in enumerate(rad):
        x, y = pos[3 * i], pos[3 * i + 1]
        m = 4.0 / 3.0 * math.pi * a.rho_roof * r ** 3
        rr = math.hypot(x, y)
        c = x / rr if rr > 0 else 0.0
        load += m * (j1(k * rr) * c) ** 2
        mass += m
    # integral of (J1(k r) cos theta)^2 over the disc: pi R^2 / 2 (1 - 1 / (kR)^2) J1(kR)^2
    norm = math.pi * R * R / 2.0 * (1.0 - 1.0 / (k * R) ** 2) * j1(k * R) ** 2
    eps = k * th / rho * load / norm
    f0 = math.sqrt(g * k * th) / (2.0 * math.pi)
    f1 = f0 / math.sqrt(1.0 + eps)
    if a.f1:
        print("%.7f" % f1)
        return
    s = 0.9
    w0, w1 = 2 * math.pi * f0, 2 * math.pi * f1
    # the modal force is the liquid's; the roof adds to the modal mass: F / (1 + eps)
    p0 = peak_from_rest(w0, s * w0, 1.0, a.window)
    p1 = peak_from_rest(w1, s * w0, 1.0 / (1.0 + eps), a.window)
    print("roof mass %.4g kg over %d particles; mode-weighted areal mass %.4g kg/m^2; eps = %.5f"
          % (mass, len(rad), load / norm, eps))
    print("f1 without the roof %.6f Hz, with it %.6f Hz (%+.3f %%)" % (f0, f1, 100.0 * (f1 / f0 - 1.0)))
    print("first mode under a sine at 0.9 f1 (the roofless): forced part %+.2f %% with the roof, "
          "peak over %g s from rest %+.2f %%" % (100.0 * ((1 - s * s) / (1 - (1 + eps) * s * s) - 1.0), a.window,
                                                 100.0 * (p1 / p0 - 1.0)))


if __name__ == "__main__":
    main()
