#!/usr/bin/env bash
# The run's summary (ukiyane-post --out: summary.json, summary.md, the
# response spectra, the base loads) on the seed validation tank, coarse mesh,
# 10 s of the 0.926 f1 sine: peaks against the CSV they summarise, T1 from
# the BEM against linear theory, the simulated peak against the linear-theory
# first-mode estimate and the base shear against linear theory (docs/post.md).
source "$(dirname "$0")/support/cli.sh"

sed -e 's/  surface_size: 0.03 .*/  surface_size: 0.06/' -e 's/^  interval: .*/  interval: 0.05/' \
    scenes/seed-validation.yaml > "$tmp/liquid.yaml"
"$bin/ukiyane-mesh" "$tmp/liquid.yaml" -o "$tmp/l/mesh.h5" -q 2> "$tmp/err" || bad "mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$tmp/l/results.h5" > /dev/null 2> "$tmp/err" || bad "solve: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/l/results.h5" --out "$tmp/l" > "$tmp/l/post.log" 2> "$tmp/err" || bad "post: $(cat "$tmp/err")"
for f in summary.json summary.md response_spectra.csv base_loads.csv; do
  check '[ -s "$tmp/l/$f" ]' "$f written"
done
for f in response_spectra_psa.png response_spectra_psv.png base_loads.png; do
  check '[ "$(head -c 4 "$tmp/l/$f" | od -An -c | tr -d " ")" = "211PNG" ]' "$f is a PNG"
done
check 'grep -q "^ukiyane-post: peak wave height" "$tmp/l/post.log"' "post prints the summary in short"
check 'grep -q "response_spectra_psa.png" "$tmp/l/summary.md"' "summary.md shows the spectra"
/usr/bin/python3 - "$tmp/l" > "$tmp/py.log" 2>&1 <<'PY' || bad "summary checks: $(cat "$tmp/py.log")"
import csv, json, math, sys
def table(path):  # rows keyed by column name without its unit ("right (m)" -> "right")
    return [{k.split(" (")[0]: v for k, v in r.items()} for r in csv.DictReader(open(path))]
def header(path):
    return next(csv.reader(open(path)))
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
rows = table(d + "/wave_heights.csv")
# peaks: exactly the CSV's extremes (both printed with %.10g) at the CSV's times
for p in s["probes"]:
    col = [(float(r[p["name"]]), float(r["t"])) for r in rows]
    hi, lo = max(col), min(col)
    assert p["max"]["value"] == hi[0] and p["max"]["time"] == hi[1], (p, hi)
    assert p["min"]["value"] == lo[0] and p["min"]["time"] == lo[1], (p, lo)
cl = s["contact_line"]
# the probes sit on the wall: the contact line's extremes bound theirs
assert cl["max"]["value"] >= max(p["max"]["value"] for p in s["probes"]) - 1e-12
fb = s["freeboard"]  # printed to 10 digits: the margin agrees to 1e-9 m
assert fb["freeboard"] == 0.4 and abs(fb["margin"] - (0.4 - fb["crest"])) < 1e-9 and fb["overtopping"] is False
# T1 from the BEM against linear theory, eps1 = 1.841184: the coarse mesh is within 0.5 %
g, R, h = 9.81, 0.5, 0.6
k = 1.8411837813 / R
T1 = 2 * math.pi / math.sqrt(g * k * math.tanh(k * h))
e = abs(s["periods"]["T"][0] - T1) / T1
assert e < 5e-3, ("T1", s["periods"]["T"][0], T1)
# the simulated peak within 3 % of the linear-theory first-mode estimate (the issue's target;
# the higher modes add ~2 % at 0.926 f1)
est = s["estimates"]
r = abs(est["simulated_peak"] - est["linear_first_mode"]["d"]) / est["linear_first_mode"]["d"]
assert r < 0.03, ("peak", est["simulated_peak"], est["linear_first_mode"]["d"])
# the codes' formulas (docs/post.md) from the fields they print
api = est["api650"]
assert abs(api["Ks"] - 0.578 / math.sqrt(math.tanh(3.68 * h / (2 * R)))) < 1e-9
assert abs(api["Tc"] - 1.8 * api["Ks"] * math.sqrt(2 * R)) < 1e-9
assert abs(api["delta_s"] - 0.42 * 2 * R * api["Af"]) < 1e-9
assert abs(est["housner_ec8"]["d"] - 0.84 * R * est["housner_ec8"]["Sa_T1"] / g) < 1e-9
# the base shear's peak within 3 % of linear theory (impulsive plus sloshing, docs/theory.md)
L = s["loads"]
r = abs(L["base_shear"]["value"] - L["base_shear_theory"]["value"]) / L["base_shear_theory"]["value"]
assert r < 0.03, ("shear", L["base_shear"], L["base_shear_theory"])
loads = table(d + "/base_loads.csv")
assert header(d + "/base_loads.csv") == ["t (s)", "shear_x (N)", "shear_y (N)", "moment_x (N m)", "moment_y (N m)",
                                         "moment_wall_x (N m)", "moment_wall_y (N m)", "shear_x_theory (N)",
                                         "shear_y_theory (N)"], header(d + "/base_loads.csv")
assert header(d + "/response_spectra.csv")[:3] == ["T (s)", "psa_x_0.5% (m/s^2)", "psv_x_0.5% (m/s)"], \
    header(d + "/response_spectra.csv")
# the CSV prints each component to 10 digits: its magnitude agrees to 1e-9
assert abs(max(math.hypot(float(x["shear_x"]), float(x["shear_y"])) for x in loads) - L["base_shear"]["value"]) <= 1e-9 * L["base_shear"]["value"]
# spectra: PSA = (2 pi / T) PSV in every row
for x in table(d + "/response_spectra.csv"):
    T = float(x["T"])
    for z in ("0.5", "1"):
        a, v = float(x["psa_x_%s%%" % z]), float(x["psv_x_%s%%" % z])
        assert abs(a - 2 * math.pi / T * v) <= 1e-8 * a + 1e-300, (T, a, v)
print("ok")
print("T1 BEM %.6f s, theory %.6f s (%+.3f %%); peak %.5g m, linear first mode %.5g m (%+.2f %%); "
      "base shear %.5g N, theory %.5g N (%+.2f %%)" % (
      s["periods"]["T"][0], T1, 100 * (s["periods"]["T"][0] - T1) / T1, est["simulated_peak"],
      est["linear_first_mode"]["d"], 100 * (est["simulated_peak"] / est["linear_first_mode"]["d"] - 1),
      L["base_shear"]["value"], L["base_shear_theory"]["value"],
      100 * (L["base_shear"]["value"] / L["base_shear_theory"]["value"] - 1)))
PY
check 'grep -q "^ok" "$tmp/py.log"' "summary fields"
grep "^T1" "$tmp/py.log"

# --probe and --times resample the stored surface: a probe at the scene probe's own point
# reads its column exactly; a time between two records is their linear interpolation
"$bin/ukiyane-post" "$tmp/l/results.h5" --out "$tmp/p" -q --probe r2:0.5,0 --probe mid:0.25,0.1 \
  --times 1.025,7.15 2> "$tmp/err" || bad "post --probe --times: $(cat "$tmp/err")"
/usr/bin/python3 - "$tmp/p" > "$tmp/py.log" 2>&1 <<'PY' || bad "resample checks: $(cat "$tmp/py.log")"
import csv, sys
def table(path):  # rows keyed by column name without its unit ("right (m)" -> "right")
    return [{k.split(" (")[0]: v for k, v in r.items()} for r in csv.DictReader(open(path))]
def header(path):
    return next(csv.reader(open(path)))
d = sys.argv[1]
w = table(d + "/wave_heights.csv")
assert header(d + "/wave_heights.csv") == ["t (s)", "right (m)", "left (m)", "r2 (m)", "mid (m)"], list(w[0].keys())
assert all(r["right"] == r["r2"] for r in w)
p = {float(r["t"]): r for r in table(d + "/probes_times.csv")}
assert header(d + "/probes_times.csv") == ["t (s)", "right (m)", "left (m)", "r2 (m)", "mid (m)"]
rec = {float(r["t"]): r for r in w}
assert p[7.15] == dict(rec[7.15], t=p[7.15]["t"])  # a record's own time: the record
for name in ("right", "left", "mid"):  # 1.025 s: halfway between the records at 1.0 and 1.05 s
    want = 0.5 * (float(rec[1.0][name]) + float(rec[1.05][name]))
    assert abs(float(p[1.025][name]) - want) <= 1e-9 * abs(want) + 1e-15, (name, p[1.025][name], want)
st = table(d + "/surface_times.csv")
assert header(d + "/surface_times.csv") == ["node", "x (m)", "y (m)", "z (m)", "eta_1.025 (m)", "eta_7.15 (m)"]
assert "eta_1.025" in st[0] and "eta_7.15" in st[0]
print("ok")
PY
check 'grep -q "^ok" "$tmp/py.log"' "--probe and --times"
"$bin/ukiyane-post" "$tmp/l/results.h5" --out "$tmp/q" --probe "a b:1,2" 2> "$tmp/err"; rc=$?
check '[ $rc -eq 2 ] && grep -q "^ukiyane-post: --probe: expected NAME:X,Y" "$tmp/err"' "bad --probe: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/l/results.h5" --out "$tmp/q" --times 3,99 2> "$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && grep -q "t = 99 s is outside the records" "$tmp/err" && [ ! -e "$tmp/q/summary.json" ]' \
  "--times outside the run: $(cat "$tmp/err")"

# a floating roof (the thesis's scene for 0.05 s, with a rim seal): the roof's peaks
# against the results file itself (h5dump prints every double to 17 digits)
sed -e 's/^  end: .*/  end: 0.05/' -e 's/^  interval: .*/  interval: 0.01/' \
    -e 's/^  rim_gap: .*/  rim_gap: 0.01\n  seal: {stiffness: 1.0e4, damping: 50.0, friction: 0.3}/' \
    scenes/seed-floating-roof.yaml > "$tmp/coupled.yaml"
"$bin/ukiyane-mesh" "$tmp/coupled.yaml" -o "$tmp/c/mesh.h5" -q 2> "$tmp/err" || bad "roof mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/c/mesh.h5" -o "$tmp/c/results.h5" > /dev/null 2> "$tmp/err" \
  || bad "roof solve: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/c/results.h5" --out "$tmp/c" -q 2> "$tmp/err" || bad "roof post: $(cat "$tmp/err")"
for d in bond_forces seal_force_max time; do
  h5dump -m %.17g -d "/results/$d" -y -w 0 -o "$tmp/c/$d.txt" "$tmp/c/results.h5" > /dev/null 2>&1 \
    || bad "h5dump /results/$d"
done
/usr/bin/python3 - "$tmp/c" > "$tmp/py.log" 2>&1 <<'PY' || bad "roof summary checks: $(cat "$tmp/py.log")"
import json, re, sys
d = sys.argv[1]
def numbers(name):
    return [float(x) for x in re.findall(r"[-+0-9.eE]+", open(d + "/" + name + ".txt").read())]
s = json.load(open(d + "/summary.json"))
r = s["roof"]
t = numbers("time")
bf = numbers("bond_forces")
B = len(bf) // len(t)
assert B * len(t) == len(bf)
def same(a, b):  # the summary prints 10 digits
    return abs(a - b) <= 1e-9 * abs(b) + 1e-300
hi = max(range(len(bf)), key=lambda i: bf[i]); lo = min(range(len(bf)), key=lambda i: bf[i])
assert same(r["bond_tension"]["value"], bf[hi]) and r["bond_tension"]["value"] >= 0, (r["bond_tension"], bf[hi])
assert same(r["bond_compression"]["value"], bf[lo]) and r["bond_compression"]["value"] < 0, r["bond_compression"]
# the same spring's force at the reported time
k = t.index(min(t, key=lambda x: abs(x - r["bond_compression"]["time"])))
assert same(bf[k * B + r["bond_compression"]["bond"]], bf[lo])
seal = numbers("seal_force_max")
assert same(r["seal_force_max"]["value"], max(seal)) and max(seal) > 0
# T1 from the BEM with the roof's mass on the surface: the heavy seed roof lengthens it by
# 9 % over the bare tank's; against the limp-membrane theory (uniform areal mass) within 1 %
p = s["periods"]
assert p["source"].startswith("BEM") and "roof's mass" in p["source"], p["source"]
import math
k, h, g = 1.841183781 / 0.5, 0.5, 9.81
bare = 2 * math.pi / math.sqrt(g * k * math.tanh(k * h))
assert p["T"][0] > 1.05 * bare, (p["T"][0], bare)
assert abs(p["T"][0] - p["T1_limp_roof"]) < 0.01 * p["T1_limp_roof"], (p["T"][0], p["T1_limp_roof"])
print("ok")
PY
check 'grep -q "^ok" "$tmp/py.log"' "roof summary fields"

# no time.step (the plan chooses it): the spectra on a grid from the run's own step
sed -e 's/^  end: .*/  end: 1.0/' -e '/^  step: /d' "$tmp/liquid.yaml" > "$tmp/nostep.yaml"
"$bin/ukiyane-mesh" "$tmp/nostep.yaml" -o "$tmp/n/mesh.h5" -q 2> "$tmp/err" || bad "mesh nostep: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/n/mesh.h5" -o "$tmp/n/results.h5" -q 2> "$tmp/err" || bad "solve nostep: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/n/results.h5" --out "$tmp/n" -q 2> "$tmp/err" || bad "post nostep: $(cat "$tmp/err")"
check '[ "$(wc -l < "$tmp/n/response_spectra.csv")" -eq 201 ]' "no time.step: no response spectra ($(ls "$tmp/n"))"

finish
