#!/usr/bin/env python3
"""Write a synthetic long-period ground acceleration as an excitation table.

What it is: a SYNTHETIC horizontal ground acceleration, not a recorded motion
and not a fit to any record.  It is built to have the features that made the
2003 Tokachi-oki earthquake damage floating-roof tanks at Tomakomai, so that a
full-size tank can be run under something of that kind:

  - the 26 September 2003 Tokachi-oki earthquake (JMA magnitude 8.0) off
    south-eastern Hokkaido; Tomakomai, in the Yufutsu plain, lies some
    200-300 km from the source;
  - the thick sediments of the Yufutsu plain amplified ground motion of periods
    of several seconds: the Fire Research Institute's survey (Zama, Hatayama,
    Nishi, Yamada, Hirokawa, Inoue) reports sloshing of about 2-3 m in
    large tanks, two tank fires and seven sunk floating roofs, and relates
    them to the 1 %-damped velocity response in the band of about 4 to 10 s; the microtremor-array
    study of the plain (Koketsu, Sasatani, Furumura, Hatayama et al.) finds the
    amplification at periods near 7-8 s largest at the refinery whose tank burned;
  - at distances beyond about 150 km the long-period motion is carried by
    surface waves and lasts far longer than the short-period shaking: large
    long-period motion was seen at Tomakomai but not at Kushiro, nearer the
    source (NRIFD's notes on long-period ground motion).

How it is made (all amplitudes come from a fixed seed, so the output is the
same on every run):

  body:    short-period body waves, periods 0.2-2 s: 240 sinusoids of random
           frequency in 0.5-5 Hz and random phase, amplitude falling as 1/f
           above 1 Hz, under the envelope (s/tp)^2 exp(2 (1 - s/tp)),
           s = t - 3 s, tp = 8 s: onset at 3 s, peak at 11 s, down to 14 %
           at 28 s and 2 % at 38 s;
  surface: a dispersed surface-wave train, periods 3.5-12 s: 300 Gaussian wave
           packets, their periods on a jittered logarithmic grid, random
           phases, each arriving at the group time
           t_g = 40 s + 40 s (10 s - T) / 6 s (normal dispersion: the longer
           periods first, 10 s at 40 s, 7 s at 60 s, 4 s at 80 s), of width
           sigma = 5 s + T / 2; the packets' ground-velocity amplitudes a
           Gaussian in ln T about 7 s (sigma 0.35, the basin's resonance) over
           a floor of 0.3; the whole train ramped in over the first 20 s;
  ends:    a 10 s cosine taper to zero at the end (the body envelope starts at
           zero), then two corrections of the shape sin^2(pi t / D) and
           sin^2(pi t / D)(t - D/2), periods of 75 s and longer, that make the
           ground velocity and displacement zero at the end (so the mean
           acceleration is zero too) without touching the 3.5-12 s band;
  scale:   the body part so that the peak ground acceleration is --pga
           (0.65 m/s^2), the surface part so that the mean pseudo-velocity
           response over 6-8 s (0.25 s apart), 0.5 % damping, is --psv
           (0.80 m/s); the two are found together by a fixed-point iteration.

The first sloshing period of the full-scale tank of
scenes/full-scale-single-deck.yaml (R 21.35 m, depth 18 m) is 7.14 s.

Output: two columns, t (s) and a (m/s^2), comma separated, `#` comments
(docs/scenes.md, excitation); 6 significant digits.  --report prints the
checks instead: peak ground acceleration, velocity and displacement, the end
values, and the pseudo-velocity response spectrum (exact for a piecewise-linear
acceleration, Nigam and Jennings 1969; cross-checked with a Newmark
average-acceleration integration at 1/20 of the step).  No dependencies beyond
python3.

Example (the shipped file):
    python3 scripts/long-period.py -o scenes/records/long-period-150s.csv
    python3 scripts/long-period.py --report

Check of the shipped file (python3 scripts/long-period.py --check
scenes/records/long-period-150s.csv; the same as --report): 7501 samples;
PGA 0.650 m/s^2 at 8.64 s (after 35 s at most 0.101 m/s^2); PGV 0.103 m/s at
63.6 s; PGD 0.130 m at 48.5 s; end velocity 1e-7 m/s, end displacement 2e-5 m.
pSv at 0.5 % damping, m/s (Newmark agrees to 1e-4):
    T s    2     3     4     5     6     7     7.14  8     10    12
    pSv  0.240 0.080 0.236 0.318 0.886 0.840 0.807 0.624 0.338 0.247
so at the full-scale tank's first sloshing period (7.14 s) pSv = 0.81 m/s,
pseudo-acceleration 0.71 m/s^2.
"""
import argparse
import math
import random
import sys

from table_file import write_lines

SEED = 20030926  # the date of the earthquake


def body_waves(t, rng):
    """Short-period body-wave part, unscaled."""
    comps = []
    for _ in range(240):
        f = rng.uniform(0.5, 5.0)
        amp = 1.0 if f <= 1.0 else 1.0 / f
        comps.append((2.0 * math.pi * f, rng.uniform(0.0, 2.0 * math.pi), amp))
    t0, tp = 3.0, 8.0
    out = []
    for ti in t:
        s = ti - t0
        if s <= 0.0:
            out.append(0.0)
            continue
        env = (s / tp) ** 2 * math.exp(2.0 * (1.0 - s / tp))
        if env < 1e-12:
            out.append(0.0)
            continue
        out.append(env * sum(a * math.cos(w * ti + p) for w, p, a in comps))
    return out


def surface_waves(t, rng):
    """Dispersed long-period surface-wave train, unscaled."""
    packets = []
    n = 300
    lo, hi = math.log(3.5), math.log(12.0)
    for k in range(n):
        period = math.exp(lo + (hi - lo) * (k + rng.random()) / n)  # jittered log grid
        phase = rng.uniform(0.0, 2.0 * math.pi)
        tg = 40.0 + 40.0 * (10.0 - period) / 6.0
        sig = 5.0 + 0.5 * period
        weight = 0.3 + math.exp(-0.5 * ((math.log(period) - math.log(7.0)) / 0.35) ** 2)
        # acceleration amplitude of a packet whose velocity amplitude is the weight
        packets.append((2.0 * math.pi / period, phase, tg, sig, weight * 2.0 * math.pi / period))
    out = []
    for ti in t:
        v = 0.0
        for w, p, tg, sig, a in packets:
            x = (ti - tg) / sig
            if abs(x) < 6.0:
                v += a * math.exp(-0.5 * x * x) * math.cos(w * (ti - tg) + p)
        ramp = 1.0 if ti >= 20.0 else 0.5 * (1.0 - math.cos(math.pi * ti / 20.0))
        out.append(ramp * v)
    return out


def end_taper(t, duration, width=10.0):
    return [1.0 if ti < duration - width else 0.5 * (1.0 + math.cos(math.pi * (ti - duration + width) / width))
            for ti in t]


def integrate(a, dt):
    """Velocity and displacement of a piecewise-linear acceleration (exact)."""
    v, d = [0.0], [0.0]
    for i in range(1, len(a)):
        d.append(d[-1] + v[-1] * dt + dt * dt * (2.0 * a[i - 1] + a[i]) / 6.0)
        v.append(v[-1] + 0.5 * dt * (a[i - 1] + a[i]))
    return v, d


def baseline(a, t, dt, duration):
    """Subtract c1 h + c2 h (t - D/2), h = sin^2(pi t / D), so that the final
    velocity and displacement are zero (both are linear in c1, c2)."""
    h = [math.sin(math.pi * ti / duration) ** 2 for ti in t]
    g = [hi * (ti - 0.5 * duration) for hi, ti in zip(h, t)]

    def ends(x):
        v, d = integrate(x, dt)
        return v[-1], d[-1]

    va, da = ends(a)
    vh, dh = ends(h)
    vg, dg = ends(g)
    det = vh * dg - vg * dh
    c1 = (va * dg - vg * da) / det
    c2 = (vh * da - va * dh) / det
    return [ai - c1 * hi - c2 * gi for ai, hi, gi in zip(a, h, g)]


def nigam_jennings(ag, dt, period, zeta):
    """Peak relative displacement of x'' + 2 zeta w x' + w^2 x = -ag(t), ag
    piecewise linear between samples (exact), followed by two periods of zero
    input so that a peak after the end is caught."""
    w = 2.0 * math.pi / period
    sq = math.sqrt(1.0 - zeta * zeta)
    wd = w * sq
    e = math.exp(-zeta * w * dt)
    s, c = math.sin(wd * dt), math.cos(wd * dt)
    a11 = e * (zeta / sq * s + c)
    a12 = e * s / wd
    a21 = -w / sq * e * s
    a22 = e * (c - zeta / sq * s)
    k1 = (2.0 * zeta * zeta - 1.0) / (w * w * dt)
    k2 = 2.0 * zeta / (w ** 3 * dt)
    b11 = e * ((k1 + zeta / w) * s / wd + (k2 + 1.0 / (w * w)) * c) - k2
    b12 = -e * (k1 * s / wd + k2 * c) - 1.0 / (w * w) + k2
    b21 = (e * ((k1 + zeta / w) * (c - zeta / sq * s) - (k2 + 1.0 / (w * w)) * (wd * s + zeta * w * c))
           + 1.0 / (w * w * dt))
    b22 = -e * (k1 * (c - zeta / sq * s) - k2 * (wd * s + zeta * w * c)) - 1.0 / (w * w * dt)
    x = v = peak = 0.0
    tpeak = 0.0
    tail = int(math.ceil(2.0 * period / dt))
    seq = list(ag) + [0.0] * tail
    for i in range(len(seq) - 1):
        x, v = (a11 * x + a12 * v + b11 * seq[i] + b12 * seq[i + 1],
                a21 * x + a22 * v + b21 * seq[i] + b22 * seq[i + 1])
        if abs(x) > peak:
            peak, tpeak = abs(x), (i + 1) * dt
    return peak, tpeak


def newmark(ag, dt, period, zeta, sub=20):
    """The same peak by Newmark's average acceleration (trapezoidal) rule at
    dt / sub, the input interpolated linearly: the cross-check."""
    w = 2.0 * math.pi / period
    h = dt / sub
    seq = list(ag) + [0.0] * int(math.ceil(2.0 * period / dt))
    x = v = 0.0
    acc = -seq[0]
    keff = w * w + 2.0 * zeta * w * 2.0 / h + 4.0 / (h * h)
    peak = 0.0
    for i in range(len(seq) - 1):
        for j in range(1, sub + 1):
            p = -(seq[i] + (seq[i + 1] - seq[i]) * j / sub)
            rhs = (p + (4.0 / (h * h)) * x + (4.0 / h) * v + acc
                   + 2.0 * zeta * w * ((2.0 / h) * x + v))
            xn = rhs / keff
            vn = 2.0 * (xn - x) / h - v
            acc = p - 2.0 * zeta * w * vn - w * w * xn
            x, v = xn, vn
            peak = max(peak, abs(x))
    return peak


def psv(ag, dt, period, zeta):
    return 2.0 * math.pi / period * nigam_jennings(ag, dt, period, zeta)[0]


def band(ag, dt, zeta):
    """Mean pseudo-velocity response over 6-8 s (9 periods 0.25 s apart)."""
    ps = [psv(ag, dt, 6.0 + 0.25 * k, zeta) for k in range(9)]
    return sum(ps) / len(ps)


def synthesise(duration, dt, pga, psv7, zeta=0.005, seed=SEED):
    n = int(round(duration / dt))
    t = [i * dt for i in range(n + 1)]
    rng = random.Random(seed)
    taper = end_taper(t, duration)
    body = baseline([b * w for b, w in zip(body_waves(t, rng), taper)], t, dt, duration)
    surf = baseline([s * w for s, w in zip(surface_waves(t, rng), taper)], t, dt, duration)
    sb = pga / max(abs(x) for x in body)
    ss = psv7 / band(surf, dt, zeta)
    for _ in range(30):
        a = [sb * b + ss * s for b, s in zip(body, surf)]
        got_pga = max(abs(x) for x in a)
        got_psv = band(a, dt, zeta)
        if abs(got_pga / pga - 1.0) < 1e-5 and abs(got_psv / psv7 - 1.0) < 1e-5:
            break
        sb *= pga / got_pga
        ss *= psv7 / got_psv
    a = [sb * b + ss * s for b, s in zip(body, surf)]
    a[0] = a[-1] = 0.0
    return t, a


def rounded(x):
    return float(f"{x:.6g}")


def report(t, a, dt, zeta):
    v, d = integrate(a, dt)
    ipga = max(range(len(a)), key=lambda i: abs(a[i]))
    ipgv = max(range(len(v)), key=lambda i: abs(v[i]))
    ipgd = max(range(len(d)), key=lambda i: abs(d[i]))
    mean = sum(a) / len(a)
    print(f"samples {len(a)}, step {dt:g} s, duration {t[-1]:g} s")
    print(f"peak ground acceleration {abs(a[ipga]):.4f} m/s^2 at {t[ipga]:.2f} s")
    print(f"peak ground velocity     {abs(v[ipgv]):.4f} m/s   at {t[ipgv]:.2f} s")
    print(f"peak ground displacement {abs(d[ipgd]):.4f} m     at {t[ipgd]:.2f} s")
    print(f"mean acceleration {mean:.3e} m/s^2; end velocity {v[-1]:.3e} m/s, end displacement {d[-1]:.3e} m")
    early = max(abs(x) for x, ti in zip(a, t) if ti < 30.0)
    late = max(abs(x) for x, ti in zip(a, t) if ti >= 35.0)
    print(f"peak |a| before 30 s {early:.4f} m/s^2, after 35 s {late:.4f} m/s^2")
    print(f"pseudo-velocity response, damping {100 * zeta:g} % (Nigam-Jennings; Newmark check at dt/20):")
    print("  period s   pSv m/s   peak at s   Newmark pSv m/s")
    for period in (0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 7.14, 8.0, 10.0, 12.0, 15.0):
        peak, tp = nigam_jennings(a, dt, period, zeta)
        w = 2.0 * math.pi / period
        nm = w * newmark(a, dt, period, zeta) if period >= 2.0 else float("nan")
        print(f"  {period:8.2f}   {w * peak:7.4f}   {tp:9.2f}   {nm:15.4f}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=150.0, help="record length in s (default 150)")
    p.add_argument("--step", type=float, default=0.02, help="sample spacing in s (default 0.02)")
    p.add_argument("--pga", type=float, default=0.65, help="peak ground acceleration in m/s^2 (default 0.65)")
    p.add_argument("--psv", type=float, default=0.80,
                   help="mean pseudo-velocity response over 6-8 s, 0.5 %% damping, in m/s (default 0.80)")
    p.add_argument("--seed", type=int, default=SEED, help=f"random seed (default {SEED})")
    p.add_argument("--report", action="store_true",
                   help="print the checks (PGA, PGV, PGD, pSv spectrum) of the table it would write")
    p.add_argument("--check", metavar="CSV", help="print the same checks for an existing table")
    p.add_argument("-o", "--output", default="-", help="output file (default stdout)")
    a = p.parse_args(argv)
    if a.check:
        t, acc = [], []
        with open(a.check) as f:
            for line in f:
                line = line.split("#")[0].replace(",", " ").split()
                if line:
                    t.append(float(line[0]))
                    acc.append(float(line[1]))
        report(t, acc, t[1] - t[0], 0.005)
        return 0
    if not (a.duration > 60.0 and 0.0 < a.step <= 0.05 and a.pga > 0 and a.psv > 0):
        p.error("duration must exceed 60 s (the surface waves arrive at 40-80 s), "
                "step in (0, 0.05] s, pga and psv positive")
    t, acc = synthesise(a.duration, a.step, a.pga, a.psv, seed=a.seed)
    acc = [rounded(x) for x in acc]
    if a.report:
        report(t, acc, a.step, 0.005)
        return 0
    lines = [
        "# SYNTHETIC long-period ground acceleration (scripts/long-period.py), not a recorded motion:",
        "# body waves 0.2-2 s in the first ~30 s, a dispersed surface-wave train 3.5-12 s peaking near 7 s",
        f"# at 40-80 s; PGA {a.pga:g} m/s^2, mean pSv over 6-8 s (0.5 %) {a.psv:g} m/s; seed {a.seed}, "
        f"{a.duration:g} s at {a.step:g} s",
        "# t (s), a (m/s^2)",
    ]
    lines += [f"{ti:.6g}, {x:.6g}" for ti, x in zip(t, acc)]
    write_lines(a.output, lines)
    return 0


if __name__ == "__main__":
    sys.exit(main())
