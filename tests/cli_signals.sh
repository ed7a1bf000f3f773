#!/usr/bin/env bash
# Runs that stop before their end: SIGINT / SIGTERM stop `ukiyane-solve run`
# at a step boundary with exit 130 / 143, one line naming the .part file that
# holds the records so far and the command that resumes it (tests/cli_resume.sh),
# and that file reads in ukiyane-post; a run that
# fails names only files that exist.
source "$(dirname "$0")/support/cli.sh"

# A long run of a coarse validation scene, damped (no resonant growth): 2 10^6
# steps, a record every 10 s.
sed -e 's/^  end: .*/  end: 20000.0/' -e 's/  surface_size: 0.03 .*/  surface_size: 0.12/' \
    -e 's/^  size: 0.06 .*/  size: 0.15/' -e 's/^  interval: 0.02/  interval: 10.0/' \
    -e 's/^  damping: 0.0 /  damping: 0.05 /' scenes/seed-validation.yaml > "$tmp/long.yaml"
"$bin/ukiyane-mesh" "$tmp/long.yaml" -o "$tmp/mesh.h5" -q 2> "$tmp/err" || bad "mesh: $(cat "$tmp/err")"

# wait_for COMMAND: poll (every 0.05 s, at most 120 s) until it succeeds
wait_for() {
  for _ in $(seq 2400); do eval "$1" && return 0; sleep 0.05; done
  return 1
}
# records FILE.h5 DIR: how many records ukiyane-post reads from it (a VTK file each)
records() { "$bin/ukiyane-post" "$1" --vtk "$2" --vtk-every 1 -q 2> /dev/null && ls "$2" | grep -c '^surface_[0-9]*\.vtk$'; }

stop_run() { # SIGNAL EXPECTED-STATUS
  local sig=$1 want=$2 out="$tmp/$1/results.h5" n
  # job control on: a background job of a script would otherwise start with SIGINT ignored
  set -m
  "$bin/ukiyane-solve" run "$tmp/mesh.h5" -o "$out" -q 2> "$tmp/$sig.err" &
  local pid=$!
  set +m
  # the signal once the file is there: it is created with the record at t = 0
  wait_for '[ -s "$out.part" ]' || bad "$sig: no $out.part within 120 s"
  kill -s "$sig" $pid
  wait_for '! kill -0 $pid 2> /dev/null' || { bad "$sig: the run did not stop within 120 s"; kill -s KILL $pid; }
  wait $pid
  local rc=$?
  check '[ $rc -eq $want ]' "$sig: exit $want (got $rc)"
  local line="ukiyane-solve: interrupted at t = [0-9.e+]+ s; the records so far are in $out.part; resume with ukiyane-solve run $tmp/mesh.h5 -o $out --resume"
  check '[ "$(wc -l < "$tmp/$sig.err")" -eq 1 ] && grep -Eq "^$line\$" "$tmp/$sig.err"' \
    "$sig: one line naming the .part file and the command that resumes it: $(cat "$tmp/$sig.err")"
  check '[ -s "$out.part" ] && [ ! -e "$out" ]' "$sig: the .part file kept, no results.h5"
  # every record before the stop reads back, the last within one interval of the stop time
  n=$(records "$out.part" "$tmp/$sig/post")
  check '[ -n "$n" ] && [ "$n" -ge 1 ]' "$sig: ukiyane-post reads the .part file (${n:-no} records)"
  local t_stop t_last
  t_stop=$(sed -n 's/.*interrupted at t = \([0-9.e+]*\) s.*/\1/p' "$tmp/$sig.err")
  t_last=$(grep -o '"time": [0-9.e+]*' "$tmp/$sig/post/surface.vtk.series" 2> /dev/null | tail -1 | cut -d' ' -f2)
  check '[ -n "$t_last" ] && [ -n "$t_stop" ] && awk -v a="$t_last" -v b="$t_stop" "BEGIN {exit !(a <= b && b < a + 10.0 + 1e-9)}"' \
    "$sig: the last record (t = $t_last s) is the last one before the stop (t = $t_stop s)"
}
stop_run INT 130
stop_run TERM 143

# A run that fails part-way (the wave grows past the largest double): the
# message names the .part file, which exists, and nothing else of the output.
sed -e 's/^  end: .*/  end: 10.0/' -e 's/  surface_size: 0.03 .*/  surface_size: 0.12/' -e 's/^  size: 0.06 .*/  size: 0.15/' \
    -e 's/amplitude: 0.050522/amplitude: 1.0e308/' scenes/seed-validation.yaml > "$tmp/huge.yaml"
"$bin/ukiyane-mesh" "$tmp/huge.yaml" -o "$tmp/huge/mesh.h5" -q 2> "$tmp/err" || bad "huge mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/huge/mesh.h5" -o "$tmp/huge/results.h5" -q 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ]' "failing run: exit 1, one line (rc $rc: $(cat "$tmp/err"))"
check 'grep -q "records so far kept in $tmp/huge/results.h5.part)" "$tmp/err" && [ -s "$tmp/huge/results.h5.part" ]' \
  "failing run: names the .part file, which exists: $(cat "$tmp/err")"
for f in $(grep -o "$tmp/[^ ):]*" "$tmp/err"); do
  check '[ -e "$f" ]' "failing run: the message names $f, which does not exist"
done
check '[ ! -e "$tmp/huge/results.h5" ]' "failing run: no results.h5"

finish
