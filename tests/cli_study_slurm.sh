#!/usr/bin/env bash
# ukiyane-study --backend slurm on a real single-node Slurm (tests/support/slurm.sh,
# docs/slurm-harness.md): the example study studies/tank-farm.yaml submitted as
# one array job, one case's solver killed with SIGKILL mid-run: the task is
# FAILED in Slurm, status reports the case failed, a resubmission runs that case
# alone (an array of its one index; the others' results untouched) and
# completes it; the study.csv is the local backend's (-j 2) apart from the wall
# times.  If the cluster cannot start, the test says why and fails.
source "$(dirname "$0")/support/cli.sh"
source "$(dirname "$0")/support/slurm.sh"
study="$bin/ukiyane-study"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

if ! slurm_start; then
  bad "the single-node Slurm did not start (the lines above say which daemon and why)"
  finish
  exit 1
fi

# ---- submitted, one case killed mid-run ----------------------------------------
out=$tmp/farm-slurm
victim=r5_peer-ns_single-deck
"$study" run studies/tank-farm.yaml -o "$out" --backend slurm > "$tmp/submit.log" 2>&1
rc=$?
check '[ $rc -eq 0 ]' "run --backend slurm: exit $rc: $(cat "$tmp/submit.log")"
job=$(sed -n 's/^ukiyane-study: submitted 12 cases as Slurm job \([0-9]*\) (--array=1-12; 0 already done).*/\1/p' "$tmp/submit.log")
check '[ -n "$job" ]' "submitted the 12 cases as one array job 1-12: $(cat "$tmp/submit.log")"
index=$(grep -nx "$victim" "$out/cases.list" | cut -d: -f1)
check '[ -n "$index" ]' "the victim $victim is in cases.list"
check 'grep -qx "$job 1-12" "$out/slurm/jobs"' "the submission recorded in slurm/jobs: $(cat "$out/slurm/jobs" 2> /dev/null)"
pid=""
for i in $(seq 1 1200); do # until the victim's solver runs (at most 120 s)
  pid=$(pgrep -f "^$bin/ukiyane-solve run $out/cases/$victim/mesh.h5" | head -1)
  [ -n "$pid" ] && break
  sleep 0.1
done
check '[ -n "$pid" ]' "the solver of case $victim never started under Slurm: $(squeue 2>&1 | tail -3)"
for i in $(seq 1 300); do # mid-run: its first records written (at most 30 s)
  [ -e "$out/cases/$victim/results.h5.part" ] && break
  sleep 0.1
done
[ -n "$pid" ] && kill -9 "$pid"
slurm_wait_job "$job" 300
check '[ "$(slurm_job_state "${job}_$index")" = FAILED ]' "Slurm's state of task ${job}_$index: $(slurm_job_state "${job}_$index")"
"$study" status "$out" > "$tmp/status" 2>&1
rc=$?
check '[ $rc -eq 1 ]' "status with a killed case: exit $rc, expected 1"
check 'grep -Eq "^$victim +failed +solve: killed by signal 9" "$tmp/status"' "the killed case is failed: $(cat "$tmp/status")"
check 'grep -q "^12 cases: 11 done, 1 failed, 0 running, 0 pending" "$tmp/status"' "11 done, 1 failed: $(tail -1 "$tmp/status")"

# ---- resubmitted: that case alone ------------------------------------------------
study_results_stamp "$out" "$victim" > "$tmp/before"
"$study" run studies/tank-farm.yaml -o "$out" --backend slurm --wait > "$tmp/resubmit.log" 2>&1
rc=$?
check '[ $rc -eq 0 ]' "the resubmission with --wait: exit $rc: $(tail -3 "$tmp/resubmit.log")"
check 'grep -q "^ukiyane-study: submitted 1 case as Slurm job [0-9]* (--array=$index; 11 already done)" "$tmp/resubmit.log"' \
  "the resubmission is the one case's index: $(head -2 "$tmp/resubmit.log")"
check '[ "$(wc -l < "$out/slurm/jobs")" -eq 2 ] && tail -1 "$out/slurm/jobs" | grep -Eq "^[0-9]+ $index$"' \
  "slurm/jobs: the second job ran index $index only: $(cat "$out/slurm/jobs")"
study_rerun_done "$out" "$victim" "$tmp/before"

# a third run finds nothing to do and submits nothing
"$study" run studies/tank-farm.yaml -o "$out" --backend slurm > "$tmp/third.log" 2>&1
rc=$?
check '[ $rc -eq 0 ] && grep -q "all 12 cases are done; nothing submitted" "$tmp/third.log" && [ "$(wc -l < "$out/slurm/jobs")" -eq 2 ]' \
  "a run with every case done submits nothing (rc $rc): $(cat "$tmp/third.log")"

# a task that ends before its case starts (its case's status file never written) is failed
sed -i "1i $((job + 100)) 1" "$out/slurm/jobs"
mv "$out/cases/$(sed -n 1p "$out/cases.list")/status" "$tmp/status1.keep"
"$study" status "$out" > "$tmp/status" 2>&1
check 'grep -Eq "^$(sed -n 1p "$out/cases.list") +failed +Slurm task [0-9]+_1 ended before the case started" "$tmp/status"' \
  "a case whose task left the queue without a status is failed: $(head -1 "$tmp/status")"
mv "$tmp/status1.keep" "$out/cases/$(sed -n 1p "$out/cases.list")/status"
sed -i 1d "$out/slurm/jobs"

# ---- the same study.csv as the local backend's -------------------------------
"$study" run studies/tank-farm.yaml -o "$tmp/farm-local" -j 2 > "$tmp/local.log" 2>&1
rc=$?
check '[ $rc -eq 0 ]' "the local run: exit $rc: $(tail -3 "$tmp/local.log")"
strip_wall() { # study.csv without its wall-time column
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time (s)") w = i }
           { s = ""; for (i = 1; i <= NF; i++) if (i != w) s = s (s == "" ? "" : ",") $i; print s }' "$1"
}
check '[ "$(head -1 "$out/study.csv" | tr , "\n" | grep -c "^wall_time (s)$")" -eq 1 ]' "study.csv has a wall-time column"
strip_wall "$out/study.csv" > "$tmp/slurm.csv"
strip_wall "$tmp/farm-local/study.csv" > "$tmp/local.csv"
check '[ "$(wc -l < "$tmp/slurm.csv")" -eq 13 ] && cmp -s "$tmp/slurm.csv" "$tmp/local.csv"' \
  "study.csv from Slurm is the local one apart from wall times: $(diff "$tmp/slurm.csv" "$tmp/local.csv" | head -4)"

# ---- without Slurm: one line, exit 1 -------------------------------------------
env PATH="$(mktemp -d)" "$study" run studies/tank-farm.yaml -o "$tmp/farm-none" --backend slurm > "$tmp/none.out" 2> "$tmp/none.err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/none.err")" -eq 1 ] && grep -q "sbatch not found" "$tmp/none.err"' \
  "no sbatch: exit $rc and one line: $(cat "$tmp/none.err")"

slurm_stop
check '[ -z "$(slurm_leftovers)" ]' "no process of the cluster left"
finish
