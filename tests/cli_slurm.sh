#!/usr/bin/env bash
# The single-node Slurm that the study backend's tests run on
# (tests/support/slurm.sh, docs/slurm-harness.md): it starts; a 4-task
# `sbatch --array=0-3` runs every task once, with its SLURM_ARRAY_TASK_ID, two
# at a time on two CPUs; a task killed with SIGKILL shows as FAILED, in
# scontrol and in the job-completion log, while the others are COMPLETED;
# resubmitting only its index (--array=2) runs that one alone; and once stopped,
# none of the cluster's processes is left.  A daemon that does not start fails
# the test, naming the daemon and showing its log: nothing is skipped (and the
# harness's own failure report is checked first, with a slurmd that cannot start).
cd "$(dirname "$0")/.."
source tests/support/cli.sh
source tests/support/slurm.sh

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
t_test=$(now)

# the per-task script: OUT [HANG]: OUT/task-ID gets the task's id, job and start
# and end times; task HANG writes OUT/pid-ID and waits (60 s at most) to be
# killed with kill -9 (slurm_kill_task)
cat > "$tmp/task.sh" <<'EOF'
#!/bin/bash
out=$1 hang=${2:--1} id=$SLURM_ARRAY_TASK_ID
{ echo "id $id"; echo "job $SLURM_ARRAY_JOB_ID"; echo "cpus $SLURM_CPUS_PER_TASK"; echo "start $(date +%s.%N)"; } > "$out/task-$id"
if [ "$id" = "$hang" ]; then
  echo $$ > "$out/pid-$id"
  for _ in $(seq 600); do sleep 0.1; done
else
  sleep 2
fi
echo "end $(date +%s.%N)" >> "$out/task-$id"
EOF
chmod +x "$tmp/task.sh"
submit() { # ARRAY OUT [HANG]: prints the job id
  mkdir -p "$2"
  sbatch --parsable --array="$1" --time=2 --mem=64M --cpus-per-task=1 --job-name=uk-slurm-test \
    --output="$tmp/slurm-%A_%a.out" "$tmp/task.sh" "$2" "${3:-}" | cut -d';' -f1
}
field() { sed -n "s/^$2 //p" "$1" 2> /dev/null; } # FILE KEY
# the job-completion log's record(s) of array job J, task I
jobcomp() { grep -E "ArrayJobId=$1 ArrayTaskId=$2 " "$UK_SLURM_DIR/jobcomp.txt" 2> /dev/null; }

# 0. a daemon that cannot start (a slurmd that exits at once): slurm_start names
# it, shows its log, returns 1 and leaves nothing of the cluster behind
mkdir "$tmp/stub"
cat > "$tmp/stub/slurmd" <<EOF
#!/bin/sh
[ "\$1" = -C ] && exec $(command -v slurmd) "\$@"
echo "slurmd: fatal: a stand-in slurmd that cannot start" >&2
exit 1
EOF
chmod +x "$tmp/stub/slurmd"
out=$(PATH="$tmp/stub:$PATH"; slurm_start 30 2>&1; echo "rc=$?")
check 'grep -qx "rc=1" <<< "$out"' "slurm_start with a slurmd that cannot start did not return 1: $out"
check 'grep -q "slurmd did not start" <<< "$out" && grep -q "a stand-in slurmd that cannot start" <<< "$out"' \
  "slurm_start did not name slurmd and show its log: $out"
dir=$(sed -n 's|.*last lines of \(.*\)/log/slurmd.log:$|\1|p' <<< "$out")
check '[ -n "$dir" ] && [ ! -e "$dir" ] && [ -z "$(UK_SLURM_DIR=$dir slurm_leftovers)" ]' \
  "the failed start left its folder or processes: $dir $(UK_SLURM_DIR=$dir slurm_leftovers)"

t=$(now)
if ! slurm_start 60; then
  bad "the single-node Slurm did not start (the daemon and its log are above)"
  finish
  exit 1
fi
ok
echo "cli_slurm: the cluster is up and idle in $(elapsed "$t" "$(now)") s"
dir=$UK_SLURM_DIR
check '[ -n "${SLURM_CONF:-}" ] && [ "$SLURM_CONF" = "$dir/slurm.conf" ] && [ -s "$SLURM_CONF" ]' "SLURM_CONF not exported as the folder's slurm.conf"
check '[ "$(sinfo -h -o %D)" = 1 ] && [ "$(sinfo -h -o %c)" = "$(nproc)" ]' "not one node with $(nproc) CPUs: $(sinfo -h -o '%D nodes %c cpus' 2>&1)"

# 1. four tasks, two at a time; task 2 is killed with SIGKILL
t=$(now)
job=$(submit 0-3 "$tmp/run1" 2)
check '[[ "$job" =~ ^[0-9]+$ ]]' "sbatch gave no job id: '$job'"
for ((i = 0; i < 300; i++)); do [ -s "$tmp/run1/pid-2" ] && break; sleep 0.2; done
if [ -s "$tmp/run1/pid-2" ]; then
  ok
  # the harness finds the task's processes (its script among them) and kills them
  killed=$(slurm_kill_task "$job" 2)
  check 'grep -qw "$(cat "$tmp/run1/pid-2")" <<< "$killed"' "slurm_kill_task $job 2 did not kill the task's script: '$killed'"
else
  bad "task 2 did not start within 60 s: $(squeue 2>&1)"
fi
check 'slurm_wait_job "$job" 60' "the array job did not leave the queue"
echo "cli_slurm: sbatch --array=0-3 until all four tasks left the queue (task 2 killed as soon as it ran): $(elapsed "$t" "$(now)") s"
check '[ -z "$(squeue -h -o %i)" ]' "jobs still queued: $(squeue 2>&1)"
for i in 0 1 2 3; do
  f="$tmp/run1/task-$i"
  check '[ "$(field "$f" id)" = "$i" ] && [ "$(field "$f" job)" = "$job" ] && [ "$(field "$f" cpus)" = 1 ]' \
    "task $i: no file with its id, job $job and 1 CPU: $(cat "$f" 2>&1)"
  check '[ "$(grep -c "^start " "$f" 2> /dev/null)" = 1 ]' "task $i did not run exactly once: $(cat "$f" 2>&1)"
done
for i in 0 1 3; do
  check '[ -n "$(field "$tmp/run1/task-$i" end)" ]' "task $i did not finish: $(cat "$tmp/run1/task-$i" 2>&1)"
  check '[ "$(slurm_job_state "${job}_$i")" = COMPLETED ]' "task $i: state $(slurm_job_state "${job}_$i"), not COMPLETED"
  check 'jobcomp "$job" "$i" | grep -q "JobState=COMPLETED"' "task $i: no COMPLETED record in the job-completion log"
done
check '[ -z "$(field "$tmp/run1/task-2" end)" ]' "the killed task 2 went on to its end"
check '[ "$(slurm_job_state "${job}_2")" = FAILED ]' "killed task 2: state '$(slurm_job_state "${job}_2")', not FAILED"
check 'jobcomp "$job" 2 | grep -q "JobState=FAILED"' "killed task 2: no FAILED record in the job-completion log: $(cat "$dir/jobcomp.txt")"
check '[ "$(slurm_task_states "$job" | tr "\n" ,)" = "0 COMPLETED,1 COMPLETED,2 FAILED,3 COMPLETED," ]' \
  "slurm_task_states: $(slurm_task_states "$job" | tr "\n" ,)"
# two tasks at the same time: some pair whose runs overlap
overlap=$(for i in 0 1 3; do echo "$i $(field "$tmp/run1/task-$i" start) $(field "$tmp/run1/task-$i" end)"; done |
  awk '{ id[NR] = $1; s[NR] = $2; e[NR] = $3 }
       END { for (a = 1; a <= NR; a++) for (b = a + 1; b <= NR; b++)
               if (s[a] < e[b] && s[b] < e[a]) { print id[a] " and " id[b]; exit } }')
check '[ -n "$overlap" ]' "no two tasks ran at the same time on $(nproc) CPUs: $(cat "$tmp"/run1/task-* 2>&1)"
[ -n "$overlap" ] && echo "cli_slurm: tasks $overlap ran at the same time"

# 2. only the failed index again
t=$(now)
job2=$(submit 2 "$tmp/run2")
check 'slurm_wait_job "$job2" 60' "the resubmitted task did not leave the queue"
echo "cli_slurm: sbatch --array=2 until it left the queue: $(elapsed "$t" "$(now)") s"
check '[ "$(ls "$tmp/run2")" = task-2 ]' "the resubmission ran other tasks than 2: $(ls "$tmp/run2")"
check '[ -n "$(field "$tmp/run2/task-2" end)" ] && [ "$(field "$tmp/run2/task-2" job)" = "$job2" ]' "task 2 again: $(cat "$tmp/run2/task-2" 2>&1)"
check '[ "$(slurm_job_state "${job2}_2")" = COMPLETED ]' "task 2 again: state $(slurm_job_state "${job2}_2"), not COMPLETED"
check '[ "$(grep -c "ArrayJobId=$job2 " "$dir/jobcomp.txt")" = 1 ]' "the resubmission is not one record in the job-completion log: $(grep "ArrayJobId=$job2 " "$dir/jobcomp.txt")"
check 'slurm_wait_idle 30' "the node is not idle again"

# 3. stop: nothing of the cluster is left, and stopping again is harmless
slurm_stop
left=$(UK_SLURM_DIR=$dir slurm_leftovers)
check '[ -z "$left" ]' "processes of the cluster left after slurm_stop: $left"
check '[ ! -e "$dir" ]' "the cluster's folder is left: $dir"
check '[ -z "${SLURM_CONF:-}" ] && [ -z "${UK_SLURM_DIR:-}" ]' "SLURM_CONF or UK_SLURM_DIR still set after slurm_stop"
check 'slurm_stop' "slurm_stop a second time failed"
echo "cli_slurm: the whole test took $(elapsed "$t_test" "$(now)") s"
finish
