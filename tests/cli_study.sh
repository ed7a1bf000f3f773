#!/usr/bin/env bash
# ukiyane-study (docs/studies.md): a study whose cases fail the scene check is
# refused with every error and nothing written; the example study
# studies/tank-farm.yaml runs with the local backend at -j 2, one case's solver
# killed with SIGKILL mid-run: status reports that case failed, a second run
# reruns that case alone (the others' results untouched) and completes it;
# study.csv has a row per case whose numbers are the cases' summary.json's.
source "$(dirname "$0")/support/cli.sh"
study="$bin/ukiyane-study"
base=$PWD/studies/tank-farm-base.yaml

# ---- refused studies: every error, one line each, nothing written ----------
cat > "$tmp/bad.yaml" <<EOF
study:
  base: $base
  vary:
    - key: tank.radius
      values: [-1.0, 5.0]
    - key: output.interval
      values: [0.2, 0.07]
EOF
"$study" run "$tmp/bad.yaml" -o "$tmp/bad-out" > "$tmp/out" 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ]' "a study with failing cases: exit $rc, expected 1"
check '[ "$(grep -c ": case " "$tmp/err")" -eq 3 ]' "three failing cases, one line each: $(cat "$tmp/err")"
check 'grep -q "bad.yaml:5: case _-1.0_0.2: tank.radius: " "$tmp/err"' "the radius error names the study line, case and key: $(cat "$tmp/err")"
check 'grep -q "bad.yaml:5: case _-1.0_0.07: tank.radius: " "$tmp/err"' "the second case's radius error: $(cat "$tmp/err")"
check 'grep -q "bad.yaml:7: case 5.0_0.07: output.interval: .*not a whole number of steps" "$tmp/err"' \
  "the interval error names its case and key: $(cat "$tmp/err")"
check 'grep -q "3 of 4 cases fail the scene check; nothing written" "$tmp/err"' "the count line: $(tail -1 "$tmp/err")"
check '[ ! -e "$tmp/bad-out" ] && [ -z "$(ls "$tmp" | grep "bad-out")" ]' "nothing written for a refused study: $(ls "$tmp")"

# a key the base scene does not have, a value of the wrong kind: the study's line and key
printf 'study:\n  base: %s\n  vary:\n    - key: tank.radios\n      values: [1.0]\n' "$base" > "$tmp/nokey.yaml"
"$study" check "$tmp/nokey.yaml" > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "nokey.yaml:4: tank.radios: no such key in the base scene" "$tmp/err"' \
  "an unknown key: one line naming file, line and key (rc $rc): $(cat "$tmp/err")"
printf 'study:\n  base: %s\n  vary:\n    - key: tank.radius\n      values: [1.0, big]\n' "$base" > "$tmp/kind.yaml"
"$study" check "$tmp/kind.yaml" > /dev/null 2> "$tmp/err"
check 'grep -q "kind.yaml:5: tank.radius: expected a number like tank.radius in the base scene (5.0), got \"big\"" "$tmp/err"' \
  "a value of the wrong kind: $(cat "$tmp/err")"
# an unknown backend: one line, nothing written (--backend slurm: tests/cli_study_slurm.sh)
"$study" run studies/tank-farm.yaml -o "$tmp/pbs-out" --backend pbs > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "backend pbs: expected local or slurm" "$tmp/err" && [ ! -e "$tmp/pbs-out" ]' \
  "--backend pbs: one line, nothing written (rc $rc): $(cat "$tmp/err")"

# ---- the example study, one case killed mid-run -----------------------------
out=$tmp/farm
victim=r3_knet-ew_single-deck
"$study" run studies/tank-farm.yaml -o "$out" -j 2 > "$tmp/run1.log" 2>&1 &
run_pid=$!
pid=""
for i in $(seq 1 600); do # until the victim's solver runs (at most 60 s)
  pid=$(pgrep -f "^$bin/ukiyane-solve run $out/cases/$victim/mesh.h5" | head -1) # the solver, not its stage wrapper
  [ -n "$pid" ] && break
  sleep 0.1
done
check '[ -n "$pid" ]' "the solver of case $victim never started: $(cat "$tmp/run1.log")"
for i in $(seq 1 300); do # mid-run: its first records written (at most 30 s)
  [ -e "$out/cases/$victim/results.h5.part" ] && break
  sleep 0.1
done
[ -n "$pid" ] && kill -9 "$pid"
wait $run_pid
rc=$?
check '[ $rc -eq 1 ]' "run with a killed case: exit $rc, expected 1"
"$study" status "$out" > "$tmp/status" 2>&1
rc=$?
check '[ $rc -eq 1 ]' "status with a failed case: exit $rc, expected 1"
check 'grep -Eq "^$victim +failed +solve: killed by signal 9 \(SIGKILL\)" "$tmp/status"' "the killed case is failed: $(cat "$tmp/status")"
check 'grep -q "^12 cases: 11 done, 1 failed, 0 running, 0 pending" "$tmp/status"' "11 done, 1 failed: $(tail -1 "$tmp/status")"
check '[ -e "$out/cases/$victim/results.h5.part" ] && [ ! -e "$out/cases/$victim/results.h5" ]' "the killed solver left only results.h5.part"

# the others' results before the rerun
study_results_stamp "$out" "$victim" > "$tmp/before"
"$study" run studies/tank-farm.yaml -o "$out" -j 2 > "$tmp/run2.log" 2>&1
rc=$?
check '[ $rc -eq 0 ]' "the second run: exit $rc: $(tail -3 "$tmp/run2.log")"
check '[ "$(grep -c "^ukiyane-study: case .* done" "$tmp/run2.log")" -eq 1 ] && grep -q "^ukiyane-study: case $victim done" "$tmp/run2.log"' \
  "the second run ran the killed case alone: $(grep "case .* done" "$tmp/run2.log")"
study_rerun_done "$out" "$victim" "$tmp/before"

# a case whose status says running but whose process is gone is failed
cp "$out/cases/$victim/status" "$tmp/status.keep"
sleep 0.1 & gone=$!; wait $gone
echo "running $gone $(hostname) 0 solve" > "$out/cases/$victim/status"
"$study" status "$out" > "$tmp/status" 2>&1
check 'grep -Eq "^$victim +failed +solve: killed while it ran \(process $gone is gone\)" "$tmp/status"' \
  "running with its process gone is failed: $(grep "^$victim" "$tmp/status")"
cp "$tmp/status.keep" "$out/cases/$victim/status"

# the per-case command (a Slurm array task's) from another folder: nothing left to do
(cd / && make -s -f "$out/Makefile" r5_peer-ns_none) > "$tmp/one" 2>&1
check '[ $? -eq 0 ] && [ ! -s "$tmp/one" ]' "make -f OUT/Makefile CASE from /: a done case does nothing: $(cat "$tmp/one")"

# study.csv: one row per case, the varied values and the summaries' numbers
"$study" collect "$out" > /dev/null 2>&1
check '[ $? -eq 0 ]' "collect: exit 0"
python3 - "$out" > "$tmp/csv.txt" 2>&1 <<'EOF'
import csv, json, sys
out = sys.argv[1]
names = open(out + "/cases.list").read().split()
rows = {r["case"]: r for r in csv.DictReader(open(out + "/study.csv"))}
bad = []
if sorted(rows) != sorted(names): bad.append("rows %s, cases %s" % (sorted(rows), sorted(names)))
g = lambda v: "%.10g" % v
for n in names:
    r = rows.get(n)
    if r is None: continue
    s = json.load(open("%s/cases/%s/summary.json" % (out, n)))
    tank, record, roof = n.split("_")
    want = {"tank": tank, "record": record, "roof": roof,
            "tank.radius": {"r3": "3.0", "r5": "5.0", "r8": "8.0"}[tank],
            "T1 (s)": g(s["periods"]["T"][0]),
            "peak_wave_height (m)": g(s["contact_line"]["max"]["value"]),
            "peak_angle (deg)": g(s["contact_line"]["max"]["angle_deg"]),
            "freeboard_margin (m)": g(s["freeboard"]["margin"]),
            "api650 (m)": g(s["estimates"]["api650"]["delta_s"]),
            "housner_ec8 (m)": g(s["estimates"]["housner_ec8"]["d"])}
    want["roof_wall_contacts"] = "" # no roof, or the linear roof (no contacts)
    if "wall_contact_rises" in (s.get("roof") or {}): bad.append(n + ": summary.json has wall contacts")
    if roof == "none": want["roof_bond_force (N)"] = ""
    else: want["roof_bond_force (N)"] = g(max(s["roof"]["bond_tension"]["value"], abs(s["roof"]["bond_compression"]["value"])))
    for k, v in want.items():
        if r.get(k) != v: bad.append("%s %s: %r, summary.json %r" % (n, k, r.get(k), v))
    if not float(r["wall_time (s)"]) > 0: bad.append(n + " wall time")
print("\n".join(bad) if bad else "ok")
EOF
check '[ "$(cat "$tmp/csv.txt")" = ok ]' "study.csv against the summaries: $(cat "$tmp/csv.txt")"
for p in peak_vs_T1 freeboard_margin peak_vs_codes; do
  check '[ -s "$out/$p.png" ]' "the plot $p.png"
done

# an OUT made from another study is refused, and left as it was
printf 'study:\n  base: %s\n  vary:\n    - key: tank.radius\n      values: [4.0]\n' "$base" > "$tmp/other.yaml"
"$study" run "$tmp/other.yaml" -o "$out" > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -q "made from another study" "$tmp/err" && [ "$(wc -l < "$out/cases.list")" -eq 12 ]' \
  "another study into the same OUT: refused (rc $rc): $(cat "$tmp/err")"
finish
