#!/usr/bin/env bash
# The mesh against its scene (mesher/lib/uk_mesh_fit.c): a .geo tank whose
# depth is not tank.liquid_depth, or whose "surface" is not at z = 0, is an
# error naming the key and both values, with no case file; a smallest
# triangle angle below 10 deg is a warning on stderr naming the value, the
# place and the key to change, and the mesh is still written.
source "$(dirname "$0")/support/cli.sh"

mkdir -p "$tmp/g"
cp geometries/conical-bottom.geo "$tmp/g/"
sed -e 's#\.\./geometries/##' -e 's/^  liquid_depth: 0.6 .*/  liquid_depth: 0.3/' scenes/conical-bottom.yaml > "$tmp/g/shallow.yaml"
"$bin/ukiyane-mesh" "$tmp/g/shallow.yaml" -o "$tmp/g/out/mesh.h5" -q > /dev/null 2> "$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && [ ! -e "$tmp/g/out" ] &&
       grep -qF "shallow.yaml:6:17: tank.liquid_depth: 0.3 m does not match '"'$tmp/g/conical-bottom.geo'"', whose liquid reaches from the still level z = 0 down to z = -0.6 m: expected tank.liquid_depth: 0.6" "$tmp/err"' \
  "liquid_depth 0.3 on the 0.6 m cone: rc $rc, $(cat "$tmp/err")"
sed -e 's#\.\./geometries/##' scenes/conical-bottom.yaml > "$tmp/g/right.yaml"
check '"$bin/ukiyane-mesh" "$tmp/g/right.yaml" -o "$tmp/g/right.h5" -q 2> "$tmp/err"' "the cone at its depth: $(cat "$tmp/err")"

# a box whose "surface" is at z = 0.1, not the still level
cat > "$tmp/g/high.geo" <<'EOF'
SetFactory("OpenCASCADE");
Box(1) = {-0.5, -0.5, -0.4, 1, 1, 0.5};
top() = Surface In BoundingBox{-1, -1, 0.09, 1, 1, 0.11};
bot() = Surface In BoundingBox{-1, -1, -0.41, 1, 1, -0.39};
wall() = Surface{:};
wall() -= top();
wall() -= bot();
Physical Surface("surface") = top();
Physical Surface("bottom") = bot();
Physical Surface("wall") = wall();
Physical Volume("liquid") = {1};
EOF
printf 'tank: {shape: geo, geo: high.geo, liquid_depth: 0.4, height: 1}\nmesh: {size: 0.1}\ntime: {end: 1, step: 0.01}\n' \
  > "$tmp/g/high.yaml"
"$bin/ukiyane-mesh" "$tmp/g/high.yaml" -o "$tmp/g/high.h5" -q 2> "$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && [ ! -e "$tmp/g/high.h5" ] &&
       grep -qF "high.yaml:1:25: tank.geo: '"'$tmp/g/high.geo'"': its physical surface \"surface\" lies at z = 0.1 to 0.1 m, expected the still level z = 0" "$tmp/err"' \
  "a surface at z = 0.1: rc $rc, $(cat "$tmp/err")"

# slivers: the seed roof's 1 cm rim gap under 0.1 m elements
"$bin/ukiyane-mesh" scenes/seed-floating-roof.yaml -o "$tmp/s/mesh.h5" > "$tmp/out" 2> "$tmp/err"; rc=$?
check '[ $rc -eq 0 ] && [ -s "$tmp/s/mesh.h5" ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] &&
       grep -Eq "^ukiyane-mesh: warning: smallest triangle angle [0-9.]+ deg \(below 10 deg\) at \([-0-9.e, ]+\) m in the rim gap: mesh.gap_size \(now 0.1 m\) below the gap.s 0.01 m, or a wider roof.rim_gap, evens it$" "$tmp/err"' \
  "the seed roof's slivers: rc $rc, $(cat "$tmp/err")"
angle=$(sed -n 's/.*min angle \([0-9.]*\) deg.*/\1/p' "$tmp/out")
check 'grep -q "angle $angle deg" "$tmp/err"' "the warning's angle is the report's ($angle): $(cat "$tmp/err")"
# with mesh.gap_size at the gap, the warning goes
sed 's/^  size: 0.1 .*/  size: 0.1\n  gap_size: 0.01/' scenes/seed-floating-roof.yaml > "$tmp/gap.yaml"
"$bin/ukiyane-mesh" "$tmp/gap.yaml" -o "$tmp/s/gap.h5" -q 2> "$tmp/err"
check '[ ! -s "$tmp/err" ]' "mesh.gap_size 0.01: no warning expected: $(cat "$tmp/err")"
"$bin/ukiyane-mesh" scenes/seed-validation.yaml -o "$tmp/s/v.h5" -q 2> "$tmp/err"
check '[ ! -s "$tmp/err" ]' "seed-validation: no warning expected: $(cat "$tmp/err")"

finish
