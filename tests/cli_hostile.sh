#!/usr/bin/env bash
# Hostile input through the programs (issue 18, docs/testing.md): each
# reproducer ends within seconds with exit 1 and one line naming the file and
# the cause, and leaves no half-written output.
set -uo pipefail
bin="${UK_BIN_DIR:?UK_BIN_DIR not set}"
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT
passed=0 failed=0
ok()  { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }
check() { if eval "$1"; then ok; else bad "$2"; fi; }
# rc 1, one line on stderr containing $2
fails_with() { # rc errfile text what
  if [ "$1" -eq 1 ] && [ "$(wc -l < "$2")" -eq 1 ] && grep -qF -- "$3" "$2"; then ok; else bad "$4: rc $1, stderr: $(cat "$2")"; fi
}

short() { # scene end -> tmp file
  sed -e "s/^  end: .*/  end: $2/" -e 's/  surface_size: 0.03 .*/  surface_size: 0.06/' "$1"
}

# item 4: a malformed number is an error, not its prefix
short scenes/seed-validation.yaml 1,5 > "$tmp/comma.yaml"
"$bin/ukiyane-mesh" "$tmp/comma.yaml" -o "$tmp/comma/mesh.h5" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" 'comma.yaml:21:8: time.end: expected a positive time in s, got "1,5"' "time.end 1,5"
check '[ ! -e "$tmp/comma/mesh.h5" ]' "no case file for a bad scene"

# item 9: work is bounded before gmsh starts (mesh.size 1e-6 kept it busy for ever)
sed 's/^  size: .*/  size: 1.0e-6/' "$tmp/comma.yaml" | sed 's/^  end: .*/  end: 1.0/' > "$tmp/tiny.yaml"
timeout 60 "$bin/ukiyane-mesh" "$tmp/tiny.yaml" -o "$tmp/tiny/mesh.h5" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "tiny.yaml:11:9: mesh.size: 1e-06 m (surface 0.06 m) asks for about" "mesh.size 1e-6"
check 'grep -q "more than mesh.max_elements = 100000" "$tmp/err"' "the limit's key is named: $(cat "$tmp/err")"

# item 7: a full disk (a file size limit stands in for it) ends with the message, not a crash
short scenes/seed-validation.yaml 1.0 > "$tmp/v.yaml"
(ulimit -f 16; trap '' XFSZ; exec "$bin/ukiyane-mesh" "$tmp/v.yaml" -o "$tmp/full/mesh.h5" -q) 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "cannot finish writing $tmp/full/mesh.h5.tmp: File too large" "mesh on a full disk"
check '[ ! -e "$tmp/full" ]' "mesh on a full disk leaves nothing, not even its folder: $(ls "$tmp/full" 2>&1)"

# item 3: a .geo may not run commands, also in a file it includes
mkdir -p "$tmp/geo/geometries" "$tmp/geo/scenes"
cp geometries/baffled.geo "$tmp/geo/geometries/"
sed 's/^  end: .*/  end: 0.1/' scenes/baffled.yaml > "$tmp/geo/scenes/baffled.yaml"
printf 'Include "more.geo";\n' >> "$tmp/geo/geometries/baffled.geo"
printf 'x = 1;\nSystem "touch %s/ran";\n' "$tmp" > "$tmp/geo/geometries/more.geo"
"$bin/ukiyane-mesh" "$tmp/geo/scenes/baffled.yaml" -o "$tmp/geo/mesh.h5" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "geometries/more.geo:2: System runs a shell command" ".geo with System"
check '[ ! -e "$tmp/ran" ] && [ ! -e "$tmp/geo/mesh.h5" ]' "the command did not run, no case file"

# item 8: a blown-up run stops with rc 1 and a diagnosis
sed 's/amplitude: .*/amplitude: 1e300/' "$tmp/v.yaml" > "$tmp/huge.yaml"
"$bin/ukiyane-mesh" "$tmp/huge.yaml" -o "$tmp/huge/mesh.h5" -q 2> "$tmp/err" || bad "mesh huge: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/huge/mesh.h5" -o "$tmp/huge/results.h5" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "energy is inf J: the run blew up" "amplitude 1e300"
check '[ ! -e "$tmp/huge/results.h5" ]' "a blown-up run leaves no results file (only its .part)"
sed -e 's/amplitude: .*/amplitude: 200/' -e 's/^  end: .*/  end: 0.5/' scenes/seed-floating-roof.yaml > "$tmp/roof200.yaml"
"$bin/ukiyane-mesh" "$tmp/roof200.yaml" -o "$tmp/r200/mesh.h5" -q 2> "$tmp/err" || bad "mesh roof200: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/r200/mesh.h5" -o "$tmp/r200/results.h5" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "the wave leaves the tank: eta = " "200 m/s^2 on the roof scene"
check 'grep -q "is above the wall top 0.5 m" "$tmp/err"' "the wall top is named: $(cat "$tmp/err")"

# item 2: a damaged results file ends at once (it hung, HDF5 retrying as a SWMR reader)
"$bin/ukiyane-mesh" "$tmp/v.yaml" -o "$tmp/v/mesh.h5" -q 2> "$tmp/err" || bad "mesh v: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/v/mesh.h5" -o "$tmp/v/results.h5" -q 2> "$tmp/err" || bad "solve v: $(cat "$tmp/err")"
cp "$tmp/v/results.h5" "$tmp/v/bad.h5"
printf '\xff\xfe' | dd of="$tmp/v/bad.h5" bs=1 seek=30 conv=notrunc 2> /dev/null
timeout 60 "$bin/ukiyane-post" "$tmp/v/bad.h5" --out "$tmp/v/post" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "results file $tmp/v/bad.h5: it is damaged or truncated" "post of a damaged file"

# item 5: a second run on the same output fails at once
sed 's/^  end: .*/  end: 300.0/' "$tmp/v.yaml" > "$tmp/long.yaml"
"$bin/ukiyane-mesh" "$tmp/long.yaml" -o "$tmp/long/mesh.h5" -q 2> "$tmp/err" || bad "mesh long: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/long/mesh.h5" -o "$tmp/long/results.h5" -q 2> "$tmp/first.err" &
pids+=($!)
for _ in $(seq 100); do [ -s "$tmp/long/results.h5.lock" ] && break; sleep 0.1; done
"$bin/ukiyane-solve" run "$tmp/long/mesh.h5" -o "$tmp/long/results.h5" -q 2> "$tmp/err"; rc=$?
fails_with $rc "$tmp/err" "$tmp/long/results.h5 is being written by another run (process ${pids[0]} holds" "second run"
kill "${pids[0]}" 2> /dev/null
wait "${pids[0]}" 2> /dev/null
pids=()
"$bin/ukiyane-solve" run "$tmp/v/mesh.h5" -o "$tmp/long/results.h5" -q 2> "$tmp/err" || bad "a run after the first ended: $(cat "$tmp/err")"
check '[ ! -e "$tmp/long/results.h5.lock" ]' "the lock file is removed at the end"

echo "hostile: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
