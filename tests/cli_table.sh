#!/usr/bin/env bash
# excitation type table: the table is read and checked when the scene is read
# (a bad table fails ukiyane-mesh with one line naming the scene key and the
# table's file:line, and writes no case file); its rows go into mesh.h5's
# /excitation/table, and the solve and post use those: a table changed or
# removed after meshing does not change the run.
source "$(dirname "$0")/support/cli.sh"

mkdir -p "$tmp/s"
cat > "$tmp/s/table.yaml" <<'EOF'
tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}
mesh: {size: 0.1}
excitation:
  type: table
  axis: x
  file: accel.csv
time: {end: 0.4, step: 0.01}
output:
  interval: 0.02
  probes:
    - {name: right, x: 0.5, y: 0.0}
EOF
# a 2 Hz sine of 0.05 m/s^2, sampled every 0.01 s
awk 'BEGIN { print "# t (s), a (m/s^2)"; for (i = 0; i <= 50; i++) printf "%.2f, %.9f\n", i * 0.01, 0.05 * sin(2 * 3.141592653589793 * 2 * i * 0.01) }' \
  > "$tmp/s/accel.csv"

touch "$tmp/err"
check "'$bin/ukiyane-mesh' '$tmp/s/table.yaml' -o '$tmp/m/mesh.h5' -q 2> '$tmp/err'" "mesh failed: $(cat "$tmp/err")"
h5dump -g /excitation/table "$tmp/m/mesh.h5" > "$tmp/dump" 2>&1
check "grep -q 'DATASET \"time\"' '$tmp/dump' && grep -q 'DATASPACE  SIMPLE { ( 51 ) / ( 51 ) }' '$tmp/dump' &&
       grep -q 'format table, units m/s2' '$tmp/dump'" "mesh.h5 has no /excitation/table of 51 rows: $(head -30 "$tmp/dump")"

run_post() { # NAME: solve and post into $tmp/NAME
  "$bin/ukiyane-solve" run "$tmp/m/mesh.h5" -o "$tmp/$1/results.h5" -q 2> "$tmp/err" &&
    (cd "$tmp" && "$bin/ukiyane-post" "$tmp/$1/results.h5" --out "$tmp/$1/post" -q 2>> "$tmp/err")
}
check "run_post a" "solve/post with the table failed: $(cat "$tmp/err")"
# the same table scaled by 10, then none at all: the case file's rows still apply
sed -i 's/, 0\./, 9./' "$tmp/s/accel.csv"
check "run_post b" "solve/post with a changed table failed: $(cat "$tmp/err")"
rm "$tmp/s/accel.csv"
check "run_post c" "solve/post without the table failed: $(cat "$tmp/err")"
for r in b c; do
  check "cmp -s '$tmp/a/post/wave_heights.csv' '$tmp/$r/post/wave_heights.csv'" \
    "run $r differs from the run with the table as meshed (wave_heights.csv)"
  check "grep -q 'peak' '$tmp/$r/post/summary.md'" "run $r: no summary"
done
check "[ -s '$tmp/c/post/excitation.png' ]" "post wrote no excitation.png from the stored table"

# bad tables: one line naming the scene key and the table's line; no case file
expect_error() { # TABLE-TEXT expected-substring
  printf "$1" > "$tmp/s/accel.csv"
  rm -rf "$tmp/bad"
  mesh_fails "$tmp/s/table.yaml" "$tmp/bad/mesh.h5" "$2"
}
expect_error '0 0\n0.1 x\n' "table.yaml:6:9: excitation.file: $tmp/s/accel.csv:2: expected two numbers"
expect_error '0 0\n0.2 1\n0.1 2\n' "accel.csv:3: times must increase"
expect_error '# only one\n0 1\n' "accel.csv:2: expected at least two samples"
rm -f "$tmp/s/accel.csv"
"$bin/ukiyane-mesh" "$tmp/s/table.yaml" -o "$tmp/bad/mesh.h5" > /dev/null 2> "$tmp/err"
check "grep -q 'excitation.file: expected .* does not exist' '$tmp/err'" "a missing table: $(cat "$tmp/err")"

finish
