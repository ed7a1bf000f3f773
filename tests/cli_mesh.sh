#!/usr/bin/env bash
# ukiyane-mesh and ukiyane-post on every example scene; bad scenes fail with one
# clear line (file:line:column: key: ...), a non-zero exit and no output file.
source "$(dirname "$0")/support/cli.sh"

for scene in scenes/*.yaml; do
  name=$(basename "$scene" .yaml)
  if "$bin/ukiyane-mesh" "$scene" -o "$tmp/$name/mesh.h5" -q --depfile "$tmp/$name/mesh.d" 2> "$tmp/err"; then
    [ -s "$tmp/$name/mesh.h5" ] && ok || bad "$scene: no mesh.h5"
    grep -q "^$tmp/$name/mesh.h5: $scene" "$tmp/$name/mesh.d" && ok || bad "$scene: depfile does not list the scene"
    if "$bin/ukiyane-post" "$tmp/$name/mesh.h5" --vtk "$tmp/$name/vtk" -q 2> "$tmp/err"; then
      [ -s "$tmp/$name/vtk/mesh.vtk" ] && ok || bad "$scene: no mesh.vtk"
    else
      bad "$scene: ukiyane-post failed: $(cat "$tmp/err")"
    fi
  else
    bad "$scene: ukiyane-mesh failed: $(cat "$tmp/err")"
  fi
done

# scene errors: message, exit code, no output
expect_error() { # scene-text expected-substring
  printf '%s' "$1" > "$tmp/bad.yaml"
  rm -f "$tmp/bad.h5"
  "$bin/ukiyane-mesh" "$tmp/bad.yaml" -o "$tmp/bad.h5" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  [ $rc -ne 0 ] && ok || bad "exit status 0 for: $2"
  grep -qF "$2" "$tmp/err" && ok || bad "message lacks '$2': $(cat "$tmp/err")"
  [ "$(wc -l < "$tmp/err")" -eq 1 ] && ok || bad "not one line: $(cat "$tmp/err")"
  [ ! -e "$tmp/bad.h5" ] && [ ! -e "$tmp/bad.h5.tmp" ] && ok || bad "output written despite the error: $2"
}
base=$'tank:\n  shape: cylinder\n  radius: 0.5\n  liquid_depth: 0.6\n  height: 1.0\ntime: {end: 1}\n'
expect_error $'tank:\n  shape: cylinder\n  radius: abc\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n' \
  "bad.yaml:3:11: tank.radius: expected a positive length in m, got \"abc\""
expect_error "${base}colour: red"$'\n' "bad.yaml:7:9: colour: unknown key"
expect_error $'tank:\n  shape: box\n  length: 1\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n' "tank.width: missing"
expect_error "${base}liquid: {density: -5}"$'\n' "liquid.density: expected a positive density in kg/m^3, got -5"
expect_error $'tank:\n  shape: geo\n  geo: missing.geo\n  liquid_depth: 0.6\n  height: 1\ntime: {end: 1}\n' "tank.geo: expected the path of a gmsh .geo file"
expect_error $'tank: {shape: cylinder\n' "malformed YAML"
expect_error "${base}roof: {type: plate, particle_radius: 0.02, density: 20000, layers: 3}"$'\n' "roof"

# usage errors exit 2
"$bin/ukiyane-mesh" > /dev/null 2>&1; [ $? -eq 2 ] && ok || bad "no arguments: expected exit 2"
"$bin/ukiyane-mesh" scenes/seed-validation.yaml -o "$tmp/x.h5" --scale abc > /dev/null 2>&1; [ $? -eq 2 ] && ok || bad "bad --scale: expected exit 2"
"$bin/ukiyane-post" "$tmp/none.h5" --vtk "$tmp/v" > /dev/null 2> "$tmp/err"; [ $? -eq 1 ] && ok || bad "missing h5: expected exit 1"

finish
