#!/usr/bin/env bash
# Usage: bash bench/study/jobs.sh [BUILD_DIR] [DOC.md]   (from the repository root; `make bench`)
# The local backend's throughput: the example study studies/tank-farm.yaml (12
# cases) run whole with -j 1 and with -j 2, each into a fresh temporary folder;
# cases per hour of each and their ratio, into DOC.md (default docs/studies.md)
# between the lines "<!-- bench/study/jobs.sh -->" and "<!-- end -->" (replaced;
# appended when absent).  About two minutes on 2 cores.
set -euo pipefail
build="${1:-build}"
doc="${2:-docs/studies.md}"
study="$build/bin/ukiyane-study"
[ -x "$study" ] || { echo "bench/study/jobs.sh: $study not found; build first (make build)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cores=$(nproc --all) # (before OMP_NUM_THREADS, which nproc obeys)
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 # one core per case: the cases are the parallelism

load=$(cut -d' ' -f1-3 /proc/loadavg)
rows=""
declare -A rate
for j in 1 2; do
  TIMEFORMAT='%R %U %S'
  { time "$study" run studies/tank-farm.yaml -o "$tmp/j$j" -j $j > "$tmp/j$j.log" 2>&1 ||
    { cat "$tmp/j$j.log" >&2; echo "bench/study/jobs.sh: the study failed at -j $j" >&2; exit 1; }; } 2> "$tmp/j$j.time"
  read -r wall user sys < "$tmp/j$j.time"
  cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.1f", u + s }')
  n=$(wc -l < "$tmp/j$j/cases.list")
  # the cases' own wall times summed (the stages' times in each case's status)
  sum=$(awk '/^done/ { s += $2 } END { printf "%.1f", s }' "$tmp/j$j"/cases/*/status)
  wall=$(awk -v w="$wall" 'BEGIN { printf "%.1f", w }')
  rate[$j]=$(awk -v n="$n" -v w="$wall" 'BEGIN { printf "%.0f", n / w * 3600 }')
  rows+="| -j $j | $n | $wall | $sum | $cpu | ${rate[$j]} |"$'\n'
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
ratio=$(awk -v a="${rate[1]}" -v b="${rate[2]}" 'BEGIN { printf "%.2f", b / a }')

table=$(cat <<END
<!-- bench/study/jobs.sh -->
Measured by \`bash bench/study/jobs.sh\` on $(date -u +%Y-%m-%d) ($cores cores; load average $load at the start,
$load_end at the end; other work running meanwhile would share the cores and hide the second
core's gain):

| jobs | cases | wall (s) | the cases' wall times summed (s) | CPU time, user + sys (s) | cases per hour |
|---|---|---|---|---|---|
${rows}
-j 2 runs **${ratio} ×** the cases per hour of -j 1.
<!-- end -->
END
)
if grep -q '^<!-- bench/study/jobs.sh -->$' "$doc" 2>/dev/null; then
  awk -v t="$table" '/^<!-- bench\/study\/jobs.sh -->$/ { print t; skip = 1; next }
                     skip && /^<!-- end -->$/ { skip = 0; next } !skip' "$doc" > "$tmp/doc"
  cp "$tmp/doc" "$doc"
else
  printf '\n%s\n' "$table" >> "$doc"
fi
echo "bench/study/jobs.sh: -j 2 at $ratio x the cases per hour of -j 1; written to $doc"
