#!/usr/bin/env bash
# Resume (issue 16): a run stopped by SIGINT/SIGTERM or killed with SIGKILL
# continues with `ukiyane-solve run MESH -o RESULTS --resume` from the last
# checkpoint in RESULTS.part, and the finished file is byte for byte the one
# of the uninterrupted run (cmp); a kill loses at most one checkpoint
# interval; what cannot be resumed is refused in one line, the .part kept.
# Scenes: the linear liquid alone (and with output.checkpoint_every), the
# EDEM and the linear roof coupled to it, the EDEM roof alone, the nonlinear
# surface alone.
# UKIYANE_TEST_SIGNAL=SIG:STEP (docs/testing.md) raises SIG once step STEP is
# done, for stops at known steps.
source "$(dirname "$0")/support/cli.sh"

# the linear validation scene, coarse, 1 s: 100 steps, a record every 2
sed -e 's/  end: 10.0 .*/  end: 1.0/' -e 's/  surface_size: 0.03 .*/  surface_size: 0.12/' \
    -e 's/^  size: 0.06 .*/  size: 0.15/' scenes/seed-validation.yaml > "$tmp/l.yaml"
# the same with a checkpoint every 5 records (10 steps)
sed -e 's/^  interval: 0.02 .*/  interval: 0.02\n  checkpoint_every: 5/' "$tmp/l.yaml" > "$tmp/l5.yaml"
for s in l l5; do
  "$bin/ukiyane-mesh" "$tmp/$s.yaml" -o "$tmp/$s/mesh.h5" -q 2> "$tmp/err" || bad "mesh $s: $(cat "$tmp/err")"
  "$bin/ukiyane-solve" run "$tmp/$s/mesh.h5" -o "$tmp/$s/full.h5" -q 2> "$tmp/err" || bad "run $s: $(cat "$tmp/err")"
done
# two uninterrupted runs write the same bytes (no time stamps in the file)
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$tmp/l/again.h5" -q 2> /dev/null
check 'cmp -s "$tmp/l/full.h5" "$tmp/l/again.h5"' "two uninterrupted runs differ"

# checkpoints FILE: the step and records of each whole checkpoint slot ("step records" lines)
# (of a copy: h5dump opens no file that a killed writer left marked as open)
checkpoints() {
  cp "$1" "$tmp/copy.h5" && h5clear -s "$tmp/copy.h5" || return 1
  h5dump -d /checkpoint/state -b LE -o "$tmp/slots.bin" "$tmp/copy.h5" > /dev/null 2>&1 || return 1
  python3 - "$tmp/slots.bin" << 'EOF'
import struct, sys
d = open(sys.argv[1], 'rb').read()
n = len(d) // 2
for k in range(2):
    s = d[k * n:(k + 1) * n]
    magic, fp, rec, step, ordinal, size, chk, spare = struct.unpack('<8Q', s[:64])
    h = 0xcbf29ce484222325
    for b in s[:48] + s[64:64 + size]:
        h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
    if magic == 0x31305450434b4b55 and h == chk:
        print(step, rec)
EOF
}

# interrupt SCENE SIG STEP [resume options]: stop the run at STEP with SIG,
# resume it, and compare the finished file with the uninterrupted run's
interrupt() {
  local s=$1 sig=$2 step=$3 out="$tmp/$1/r.h5" rc
  rm -f "$out" "$out.part"
  UKIYANE_TEST_SIGNAL=$sig:$step "$bin/ukiyane-solve" run "$tmp/$s/mesh.h5" -o "$out" -q 2> "$tmp/err"
  rc=$?
  check '[ -s "$out.part" ] && [ ! -e "$out" ]' "$s $sig@$step: the .part kept, no results file (rc $rc)"
  "$bin/ukiyane-solve" run "$tmp/$s/mesh.h5" -o "$out" --resume -q 2> "$tmp/err2"
  local rc2=$?
  check '[ $rc2 -eq 0 ] && [ ! -s "$tmp/err2" ]' "$s $sig@$step: resume exits 0 quietly (rc $rc2: $(cat "$tmp/err2"))"
  check 'cmp -s "$tmp/$s/full.h5" "$out"' "$s $sig@$step: the resumed file differs from the uninterrupted run's"
  check '[ ! -e "$out.part" ] && [ ! -e "$out.part.new" ]' "$s $sig@$step: no .part or .part.new left"
  return $rc
}

# SIGKILL after the first step, mid-run, at the last step
for k in 1 37 100; do
  interrupt l 9 $k
  check '[ $? -eq 137 ]' "l: SIGKILL at step $k: exit 137"
done
# SIGINT between records (step 37, records every 2 steps): exit 130, one line
# naming the .part and the command that resumes it
interrupt l 2 37
rc=$?
check '[ $rc -eq 130 ]' "SIGINT: exit 130 (got $rc)"
line="ukiyane-solve: interrupted at t = 0.37 s; the records so far are in $tmp/l/r.h5.part; resume with ukiyane-solve run $tmp/l/mesh.h5 -o $tmp/l/r.h5 --resume"
check '[ "$(cat "$tmp/err")" = "$line" ]' "SIGINT message: $(cat "$tmp/err")"
interrupt l 15 60
check '[ $? -eq 143 ]' "SIGTERM: exit 143"

# a checkpoint every 5 records: a kill at step 33 keeps the checkpoint of
# step 30 (record 15) and records beyond it are computed again
out="$tmp/l5/k.h5"
UKIYANE_TEST_SIGNAL=9:33 "$bin/ukiyane-solve" run "$tmp/l5/mesh.h5" -o "$out" -q 2> /dev/null
last=$(checkpoints "$out.part" | sort -n | tail -1)
check '[ "$last" = "30 16" ]' "l5: after a kill at step 33 the last checkpoint is at step 30 with 16 records (got '$last')"
"$bin/ukiyane-solve" run "$tmp/l5/mesh.h5" -o "$out" --resume -q 2> "$tmp/err" || bad "l5 resume: $(cat "$tmp/err")"
check 'cmp -s "$tmp/l5/full.h5" "$out"' "l5: kill at step 33, resumed: differs"
# a stop between checkpoints saves the state where it stopped
UKIYANE_TEST_SIGNAL=2:33 "$bin/ukiyane-solve" run "$tmp/l5/mesh.h5" -o "$out" -q 2> /dev/null
last=$(checkpoints "$out.part" | sort -n | tail -1)
check '[ "$last" = "33 17" ]' "l5: a SIGINT at step 33 checkpoints step 33 (got '$last')"
"$bin/ukiyane-solve" run "$tmp/l5/mesh.h5" -o "$out" --resume -q 2> "$tmp/err" || bad "l5 resume: $(cat "$tmp/err")"
check 'cmp -s "$tmp/l5/full.h5" "$out"' "l5: SIGINT at step 33, resumed: differs"

# a resumed run killed again, resumed again
out="$tmp/l/twice.h5"
UKIYANE_TEST_SIGNAL=9:20 "$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$out" -q 2> /dev/null
UKIYANE_TEST_SIGNAL=9:70 "$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$out" --resume -q 2> /dev/null
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$out" --resume -q 2> "$tmp/err" || bad "twice: $(cat "$tmp/err")"
check 'cmp -s "$tmp/l/full.h5" "$out"' "killed twice, resumed twice: differs"

# SIGKILL from outside at whatever point the run is (in a record's writes,
# a checkpoint's, or a step): the resume still ends in the same file
sed -e 's/  end: 1.0/  end: 3.0/' "$tmp/l.yaml" > "$tmp/long.yaml"
"$bin/ukiyane-mesh" "$tmp/long.yaml" -o "$tmp/long/mesh.h5" -q 2> /dev/null || bad "long mesh"
"$bin/ukiyane-solve" run "$tmp/long/mesh.h5" -o "$tmp/long/full.h5" -q 2> /dev/null || bad "long run"
for delay in 0.3 0.7; do
  out="$tmp/long/k.h5"
  rm -f "$out" "$out.part"
  "$bin/ukiyane-solve" run "$tmp/long/mesh.h5" -o "$out" -q 2> /dev/null &
  pid=$!
  for _ in $(seq 600); do [ -s "$out.part" ] && break; sleep 0.05; done
  sleep $delay
  kill -s KILL $pid 2> /dev/null
  wait $pid 2> /dev/null
  [ -e "$out.part" ] && { "$bin/ukiyane-solve" run "$tmp/long/mesh.h5" -o "$out" --resume -q 2> "$tmp/err" \
    || bad "outside kill +$delay s: resume: $(cat "$tmp/err")"; }
  check 'cmp -s "$tmp/long/full.h5" "$out"' "outside kill +$delay s, resumed: differs"
done

# refused in one line, exit 1: nothing to resume
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$tmp/none/r.h5" --resume -q 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(cat "$tmp/err")" = "ukiyane-solve: $tmp/none/r.h5.part: no such file: no interrupted run to resume (run without --resume)" ]' \
  "no .part: rc $rc: $(cat "$tmp/err")"
check '[ ! -e "$tmp/none/r.h5" ] && [ ! -e "$tmp/none/r.h5.part" ]' "no .part: nothing written"
# ... another mesh's .part: refused, the .part left as it was
out="$tmp/l/other.h5"
UKIYANE_TEST_SIGNAL=9:30 "$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$out" -q 2> /dev/null
cp "$out.part" "$tmp/kept.part"
"$bin/ukiyane-solve" run "$tmp/l5/mesh.h5" -o "$out" --resume -q 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "^ukiyane-solve: $out.part: was written from another mesh, scene or build than this case file" "$tmp/err"' \
  "another mesh: rc $rc: $(cat "$tmp/err")"
check 'cmp -s "$out.part" "$tmp/kept.part" && [ ! -e "$out" ] && [ ! -e "$out.part.new" ]' "another mesh: the .part changed"
# ... a .part that is no results file
echo "not hdf5" > "$tmp/junk.h5.part"
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$tmp/junk.h5" --resume -q 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "junk.h5.part" "$tmp/err" && [ "$(cat "$tmp/junk.h5.part")" = "not hdf5" ]' \
  "junk .part: rc $rc: $(cat "$tmp/err")"
# ... a scene that cannot be resumed yet (the nonlinear surface with a roof): one line, exit 1
sed -e 's/^  end: .*/  end: 0.05/' -e 's/^  interval: .*/  interval: 0.02/' \
    -e 's/^  rim_gap: .*/  rim_gap: 0.01\n  seal: {stiffness: 1.0e4, damping: 50.0, friction: 0.3}/' \
    scenes/seed-floating-roof.yaml > "$tmp/c.yaml"
sed -e 's/^free_surface: .*/free_surface: nonlinear/' "$tmp/c.yaml" > "$tmp/cn.yaml"
"$bin/ukiyane-mesh" "$tmp/cn.yaml" -o "$tmp/cn/mesh.h5" -q 2> /dev/null || bad "cn mesh"
"$bin/ukiyane-solve" run "$tmp/cn/mesh.h5" -o "$tmp/cn/r.h5" --resume -q 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "cannot be resumed: a run of the nonlinear surface with a roof cannot be checkpointed yet" "$tmp/err"' \
  "nonlinear with a roof: refused: rc $rc: $(cat "$tmp/err")"
check '[ ! -e "$tmp/cn/r.h5" ] && [ ! -e "$tmp/cn/r.h5.part" ]' "nonlinear with a roof: nothing written"

# Roofs and the nonlinear surface: uninterrupted, then stopped (SIGKILL
# after a record, SIGINT between records) and resumed, cmp.
# c: the seed roof coupled to the linear liquid, EDEM, a rim seal with
# friction, 5 liquid steps of thousands of roof sub-steps, a record every 2;
# cm: the same roof linearised (roof.model: linear); r: the EDEM roof alone
# on the hydrostatic stand-in, 620 steps; n: the nonlinear surface, 20 steps
# (a smoothing every 10).
sed -e 's/^roof:/roof:\n  model: linear/' "$tmp/c.yaml" > "$tmp/cm.yaml"
sed -e 's/^  end: .*/  end: 2.0e-4/' -e 's/  interval: 0.02/  interval: 5.0e-5/' \
    scenes/rainwater-single-deck.yaml > "$tmp/r.yaml"
sed -e 's/^free_surface: .*/free_surface: nonlinear/' -e 's/  end: 1.0/  end: 0.2/' "$tmp/l.yaml" > "$tmp/n.yaml"
for s in c cm r n; do
  "$bin/ukiyane-mesh" "$tmp/$s.yaml" -o "$tmp/$s/mesh.h5" -q 2> "$tmp/err" || bad "mesh $s: $(cat "$tmp/err")"
  "$bin/ukiyane-solve" run "$tmp/$s/mesh.h5" -o "$tmp/$s/full.h5" -q 2> "$tmp/err" || bad "run $s: $(cat "$tmp/err")"
done
interrupt c 9 2
check '[ $? -eq 137 ]' "c: SIGKILL: exit 137"
interrupt c 2 3
check '[ $? -eq 130 ]' "c: SIGINT: exit 130"
interrupt cm 9 4
interrupt cm 2 1
interrupt r 9 311
interrupt r 2 400
interrupt n 9 10
interrupt n 2 13

# a .part.new left by a resume killed in its copy: a new run removes it
echo "left over" > "$tmp/l/stale.h5.part.new"
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$tmp/l/stale.h5" -q 2> /dev/null || bad "stale: run"
check '[ ! -e "$tmp/l/stale.h5.part.new" ] && cmp -s "$tmp/l/full.h5" "$tmp/l/stale.h5"' "stale .part.new: not removed"

# a bad output.checkpoint_every: the scene reader's one line
sed -e 's/checkpoint_every: 5/checkpoint_every: 0/' "$tmp/l5.yaml" > "$tmp/bad.yaml"
"$bin/ukiyane-mesh" "$tmp/bad.yaml" -o "$tmp/bad/mesh.h5" -q 2> "$tmp/err"
rc=$?
check '[ $rc -ne 0 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "output.checkpoint_every" "$tmp/err"' \
  "checkpoint_every: 0: $(cat "$tmp/err")"

finish
