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
# a plate roof is all deck: one spring group, the same peaks; no pontoon, no hoop force
assert list(r["bonds"]) == ["deck"] and r["bonds"]["deck"]["springs"] == B, r["bonds"]
assert r["bonds"]["deck"]["tension"] == r["bond_tension"] and r["bonds"]["deck"]["compression"] == r["bond_compression"]
assert r["hoop"] == {"file": None, "absent": "the roof has no pontoon"}, r["hoop"]
print("ok")
PY
check 'grep -q "^ok" "$tmp/py.log"' "roof summary fields"
check '[ ! -e "$tmp/c/roof_hoop_forces.csv" ] && grep -q "Pontoon hoop force: none (the roof has no pontoon)" "$tmp/c/summary.md"' \
  "a plate roof: no hoop force, and the summary says why"

# a single-deck roof (pontoon ring of 2 layers, square lattice) for 0.1 s: the spring groups'
# peaks against /results/bond_forces split by /roof/part, and the hoop force through the
# 8 cuts recomputed here from the results file's own records (docs/post.md, "Roof")
sed -e 's/^  end: .*/  end: 0.1/' -e 's/^  interval: .*/  interval: 0.01/' scenes/light-single-deck.yaml > "$tmp/deck.yaml"
"$bin/ukiyane-mesh" "$tmp/deck.yaml" -o "$tmp/d/mesh.h5" -q 2> "$tmp/err" || bad "deck mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/d/mesh.h5" -o "$tmp/d/results.h5" -q 2> "$tmp/err" || bad "deck solve: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/d/results.h5" --out "$tmp/d" > "$tmp/d/post.log" 2> "$tmp/err" || bad "deck post: $(cat "$tmp/err")"
for d in /results/bond_forces /results/roof_positions /results/time /roof/part /roof/positions /roof/bonds/pairs; do
  h5dump -m %.17g -d "$d" -y -w 0 -o "$tmp/d/$(echo "${d#/}" | tr / _).txt" "$tmp/d/results.h5" > /dev/null 2>&1 \
    || bad "h5dump $d"
done
check 'grep -q "roof_hoop_forces.png" "$tmp/d/post.log" && grep -q "roof_hoop_forces.png" "$tmp/d/summary.md"' \
  "the hoop force is plotted and shown"
/usr/bin/python3 - "$tmp/d" > "$tmp/py.log" 2>&1 <<'PY' || bad "hoop checks: $(cat "$tmp/py.log")"
import csv, json, math, re, sys
d = sys.argv[1]
def numbers(name):
    return [float(x) for x in re.findall(r"[-+0-9.eE]+", open(d + "/" + name + ".txt").read())]
t, bf, rp = numbers("results_time"), numbers("results_bond_forces"), numbers("results_roof_positions")
part, x0, pairs = [int(v) for v in numbers("roof_part")], numbers("roof_positions"), [int(v) for v in numbers("roof_bonds_pairs")]
T, P, B = len(t), len(part), len(pairs) // 2
assert len(bf) == T * B and len(rp) == 3 * T * P
s = json.load(open(d + "/summary.json"))
r = s["roof"]
def same(a, b):  # the summary and the CSV print 10 digits
    return abs(a - b) <= 1e-9 * abs(b) + 1e-12
# the groups: both particles deck (part 0), both pontoon (1), one of each (the joint)
group = ["pontoon" if part[a] == 1 and part[b] == 1 else "deck_pontoon_joint" if 1 in (part[a], part[b]) else "deck"
         for a, b in zip(pairs[0::2], pairs[1::2])]
for g in ("deck", "pontoon", "deck_pontoon_joint"):
    idx = [j for j in range(B) if group[j] == g]
    assert r["bonds"][g]["springs"] == len(idx) > 0, (g, r["bonds"][g])
    vals = [bf[k * B + j] for k in range(T) for j in idx]
    assert same(r["bonds"][g]["tension"]["value"], max(vals)), (g, r["bonds"][g]["tension"], max(vals))
    assert same(r["bonds"][g]["compression"]["value"], min(vals)), (g, r["bonds"][g]["compression"], min(vals))
    j = r["bonds"][g]["tension"]["bond"]
    assert group[j] == g and r["bonds"][g]["tension"]["particles"] == pairs[2 * j:2 * j + 2]
# the hoop force: springs with a pontoon particle that cross the half-plane at theta (at rest),
# their normal force projected on e_theta along the spring's direction at the record
def hoop(k, th):
    et, er, total = (-math.sin(th), math.cos(th)), (math.cos(th), math.sin(th)), 0.0
    for j in range(B):
        a, b = pairs[2 * j], pairs[2 * j + 1]
        if group[j] == "deck":
            continue
        sa = x0[3 * a] * et[0] + x0[3 * a + 1] * et[1]
        sb = x0[3 * b] * et[0] + x0[3 * b + 1] * et[1]
        if (sa >= 0) == (sb >= 0):
            continue
        f = sa / (sa - sb)
        if (x0[3 * a] + f * (x0[3 * b] - x0[3 * a])) * er[0] + (x0[3 * a + 1] + f * (x0[3 * b + 1] - x0[3 * a + 1])) * er[1] <= 0:
            continue
        pa, pb = rp[3 * (k * P + a):3 * (k * P + a) + 3], rp[3 * (k * P + b):3 * (k * P + b) + 3]
        dv = [pb[i] - pa[i] for i in range(3)]
        total += bf[k * B + j] * (dv[0] * et[0] + dv[1] * et[1]) / math.sqrt(sum(v * v for v in dv)) * (1 if sb >= 0 else -1)
    return total
rows = list(csv.reader(open(d + "/roof_hoop_forces.csv")))
assert rows[0] == ["t (s)"] + ["hoop_%ddeg (N)" % a for a in range(0, 360, 45)], rows[0]
assert len(rows) == T + 1
scale = max(abs(float(v)) for row in rows[1:] for v in row[1:])
for k in range(T):
    for c in range(8):
        want = hoop(k, math.radians(45 * c))
        assert abs(float(rows[k + 1][1 + c]) - want) <= 1e-9 * scale, (k, c, rows[k + 1][1 + c], want)
h = r["hoop"]
vals = [(float(row[1 + c]), float(row[0]), 45 * c) for row in rows[1:] for c in range(8)]
hi, lo = max(vals), min(vals)
assert h["file"] == "roof_hoop_forces.csv" and h["cuts_deg"] == list(range(0, 360, 45))
assert h["max"]["value"] == hi[0] and h["max"]["time"] == hi[1] and h["max"]["angle_deg"] == hi[2], (h["max"], hi)
assert h["min"]["value"] == lo[0] and h["min"]["time"] == lo[1] and h["min"]["angle_deg"] == lo[2], (h["min"], lo)
print("ok")
print("hoop force at rest %s N" % ", ".join(rows[1][1:]))
PY
check 'grep -q "^ok" "$tmp/py.log"' "spring groups and hoop force"
grep "^hoop" "$tmp/py.log"

# the linear roof's monitor in the summary: the 0.1 s run held; with a rotation limit below
# what that run reaches, the summary names the first violation the solver warned of
check '[ "$(python3 -c "import json,sys; m = json.load(open(sys.argv[1]))[\"roof\"][\"linear_monitor\"]; print(m[\"held\"], m[\"first_violation\"])" "$tmp/d/summary.json")" = "True None" ] &&
       grep -q "The linear roof (no roof-wall contact in it: its monitor checks the rim gap instead) held at all 11 records" "$tmp/d/summary.md" &&
       ! grep -q "roof-wall contact force" "$tmp/d/summary.md"' "the linear roof held: said in the summary, no contact row"
sed "s/^roof:/roof:\n  rotation_limit: 1.0e-7/" "$tmp/deck.yaml" > "$tmp/deck-tight.yaml"
"$bin/ukiyane-mesh" "$tmp/deck-tight.yaml" -o "$tmp/dt/mesh.h5" -q 2> /dev/null || bad "tight mesh"
"$bin/ukiyane-solve" run "$tmp/dt/mesh.h5" -o "$tmp/dt/results.h5" -q 2> "$tmp/dt/solve.err" || bad "tight solve: $(cat "$tmp/dt/solve.err")"
"$bin/ukiyane-post" "$tmp/dt/results.h5" --out "$tmp/dt" > /dev/null 2>&1 || bad "tight post"
warned=$(sed -n 's/.*did not hold from t = \([0-9.e+-]*\) s: roof rotation.*/\1/p' "$tmp/dt/solve.err")
check '[ -n "$warned" ] && python3 -c "
import json, sys
m = json.load(open(sys.argv[1]))[\"roof\"][\"linear_monitor\"]
v = m[\"first_violation\"]
assert m[\"held\"] is False and v[\"check\"] == \"roof rotation\" and v[\"limit\"] == 1e-7 and v[\"value\"] > 1e-7
assert abs(v[\"time\"] - float(sys.argv[2])) <= 1e-9, (v, sys.argv[2])
" "$tmp/dt/summary.json" "$warned" && grep -q "^\*\*The linear roof did not hold from t = $warned s\*\* (roof rotation" "$tmp/dt/summary.md"' \
  "a violated monitor: the summary's first violation is the solver's (t = $warned s), at the top of summary.md"

# a box tank's single deck: no ring, the summary says so and writes no hoop file
sed -e 's/^  end: .*/  end: 0.02/' -e 's/^  interval: .*/  interval: 0.01/' -e "s#file: records/#file: $PWD/scenes/records/#" \
  scenes/slab-single-deck.yaml > "$tmp/slab.yaml"
"$bin/ukiyane-mesh" "$tmp/slab.yaml" -o "$tmp/s/mesh.h5" -q 2> "$tmp/err" || bad "slab mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/s/mesh.h5" -o "$tmp/s/results.h5" -q 2> "$tmp/err" || bad "slab solve: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/s/results.h5" --out "$tmp/s" -q 2> "$tmp/err" || bad "slab post: $(cat "$tmp/err")"
check '[ ! -e "$tmp/s/roof_hoop_forces.csv" ] && grep -q "Pontoon hoop force: none (not a cylinder tank" "$tmp/s/summary.md" &&
       grep -q "\"absent\": \"not a cylinder tank" "$tmp/s/summary.json"' "a box tank: no hoop force, and the summary says why"

# a .geo tank (no radius in the scene): profiles.png from the surface's extent in the mesh, also at --times
sed -e 's/^  end: .*/  end: 0.2/' -e 's/^  interval: .*/  interval: 0.05/' -e 's/^  size: .*/  size: 0.1/' \
    -e "s#geo: ../geometries/#geo: $PWD/geometries/#" scenes/baffled.yaml > "$tmp/geo.yaml"
"$bin/ukiyane-mesh" "$tmp/geo.yaml" -o "$tmp/g/mesh.h5" -q 2> "$tmp/err" || bad "geo mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/g/mesh.h5" -o "$tmp/g/results.h5" -q 2> "$tmp/err" || bad "geo solve: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/g/results.h5" --out "$tmp/g" > "$tmp/g/post.log" 2> "$tmp/err" || bad "geo post: $(cat "$tmp/err")"
check 'grep -q "profiles.png (surface at 4 times)" "$tmp/g/post.log" &&
       [ "$(head -c 4 "$tmp/g/profiles.png" | od -An -c | tr -d " ")" = "211PNG" ]' "a .geo tank gets profiles.png"
"$bin/ukiyane-post" "$tmp/g/results.h5" --out "$tmp/g2" --times 0.05,0.125 > "$tmp/g/post2.log" 2> "$tmp/err" \
  || bad "geo post --times: $(cat "$tmp/err")"
check 'grep -q "profiles.png (surface at 2 times)" "$tmp/g/post2.log"' "a .geo tank's profiles at --times"

# no time.step (the plan chooses it): the spectra on a grid from the run's own step
sed -e 's/^  end: .*/  end: 1.0/' -e '/^  step: /d' "$tmp/liquid.yaml" > "$tmp/nostep.yaml"
"$bin/ukiyane-mesh" "$tmp/nostep.yaml" -o "$tmp/n/mesh.h5" -q 2> "$tmp/err" || bad "mesh nostep: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/n/mesh.h5" -o "$tmp/n/results.h5" -q 2> "$tmp/err" || bad "solve nostep: $(cat "$tmp/err")"
"$bin/ukiyane-post" "$tmp/n/results.h5" --out "$tmp/n" -q 2> "$tmp/err" || bad "post nostep: $(cat "$tmp/err")"
check '[ "$(wc -l < "$tmp/n/response_spectra.csv")" -eq 201 ]' "no time.step: no response spectra ($(ls "$tmp/n"))"

finish
