#!/usr/bin/env bash
# The whole pipeline on short scenes: ukiyane-mesh -> ukiyane-solve run ->
# ukiyane-post, for a liquid scene and a roof-only scene; bad input to the
# solver fails with one line and leaves no results file.
source "$(dirname "$0")/support/cli.sh"

# liquid: the seed validation scene, 1 s, coarse mesh
sed -e 's/  end: 10.0 .*/  end: 1.0/' -e 's/  surface_size: 0.03 .*/  surface_size: 0.06/' \
    scenes/seed-validation.yaml > "$tmp/liquid.yaml"
"$bin/ukiyane-mesh" "$tmp/liquid.yaml" -o "$tmp/l/mesh.h5" -q 2> "$tmp/err" || bad "mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/l/mesh.h5" -o "$tmp/l/results.h5" > "$tmp/l/solve.log" 2> "$tmp/err" \
  || bad "solve: $(cat "$tmp/err")"
check 'grep -q "^plan for" "$tmp/l/solve.log"' "the solver prints its plan first"
check 'grep -q "factored once" "$tmp/l/solve.log"' "a linear scene factors its matrix once"
check 'grep -q "no particle code runs" "$tmp/l/solve.log"' "a scene without a roof runs no particle code"
check 'grep -q "^summary: 100 steps, 51 records" "$tmp/l/solve.log"' "summary: $(grep summary "$tmp/l/solve.log")"
check '[ -s "$tmp/l/results.h5" ] && [ ! -e "$tmp/l/results.h5.part" ]' "results.h5 in place"
"$bin/ukiyane-post" "$tmp/l/results.h5" --out "$tmp/l" --vtk "$tmp/l/vtk" -q 2> "$tmp/err" || bad "post: $(cat "$tmp/err")"
check '[ "$(head -1 "$tmp/l/wave_heights.csv")" = "t (s),right (m),left (m)" ]' "wave_heights.csv header with units"
check '[ "$(wc -l < "$tmp/l/wave_heights.csv")" -eq 52 ]' "wave_heights.csv: 51 records"
check '[ "$(head -c 4 "$tmp/l/wave_heights.png" | od -An -c | tr -d " ")" = "211PNG" ]' "wave_heights.png is a PNG"
check '[ -s "$tmp/l/vtk/surface.vtk.series" ] && [ -s "$tmp/l/vtk/surface_0050.vtk" ]' "surface VTK series"
# VTK frames: 51 records are few enough for every record by default, float32 (results.h5 keeps the
# doubles); --vtk-every K writes records 0, K, 2K, ... (named by record), the series lists exactly
# those, VTK's reader reads each, post says which records became frames and removes older frames
vcheck() { /usr/bin/python3 tests/support/vtk_check.py "$@" > "$tmp/vc" 2>&1; }
check 'vcheck "$tmp/l/vtk/surface.vtk.series" --files 51' "51 frames by default: $(cat "$tmp/vc")"
n_nodes=$(h5dump -H -d /mesh/nodes "$tmp/l/results.h5" | sed -n 's/.*DATASPACE  SIMPLE { ( \([0-9]*\), 3 ).*/\1/p')
check 'vcheck "$tmp/l/vtk/surface_0050.vtk" --points "$n_nodes" --points-type float --type phi:float --type q:float --type eta:float --type pressure:float --type pressure_dynamic:float --type velocity:float --type tag:int' \
  "default frames are float32, with pressure, pressure_dynamic and the derived velocity: $(cat "$tmp/vc")"
"$bin/ukiyane-post" "$tmp/l/results.h5" --vtk "$tmp/l/vtk" --vtk-every 20 > "$tmp/l/every.log" 2> "$tmp/err" || bad "post --vtk-every: $(cat "$tmp/err")"
check 'vcheck "$tmp/l/vtk/surface.vtk.series" --files 3 && [ "$(ls "$tmp/l/vtk" | grep -c "^surface_[0-9]*\.vtk$")" -eq 3 ] && [ -s "$tmp/l/vtk/surface_0040.vtk" ]' \
  "--vtk-every 20: records 0, 20, 40 listed and on disk, the older frames removed: $(cat "$tmp/vc"; ls "$tmp/l/vtk" | head -5)"
check 'grep -q "3 files surface_0000.vtk .. surface_0040.vtk: records 0, 20, .. 40 of 51 (every 20; --vtk-every 1 for all)" "$tmp/l/every.log"' \
  "post names the records that became frames: $(grep series "$tmp/l/every.log")"
"$bin/ukiyane-post" "$tmp/l/results.h5" --vtk "$tmp/l/vd" --vtk-every 25 --vtk-double -q 2> "$tmp/err" || bad "post --vtk-double: $(cat "$tmp/err")"
check 'vcheck "$tmp/l/vd/surface_0025.vtk" --points-type double --type phi:double --type pressure_dynamic:double --type velocity:double && vcheck "$tmp/l/vd/surface.vtk.series" --files 3' \
  "--vtk-double keeps float64: $(cat "$tmp/vc")"
for bad_k in 0 -3 x 2.5; do
  "$bin/ukiyane-post" "$tmp/l/results.h5" --vtk "$tmp/l/vx" --vtk-every "$bad_k" > /dev/null 2> "$tmp/err"
  rc=$?
  check '[ $rc -eq 2 ] && grep -q "^ukiyane-post: --vtk-every: expected a whole number of records >= 1, got \"$bad_k\"$" "$tmp/err"' \
    "--vtk-every $bad_k: usage error (rc $rc): $(cat "$tmp/err")"
done
# the wave at the right wall goes down first when the tank accelerates towards +x
check 'awk -F, "NR==3 {exit !(\$2 < 0 && \$3 > 0)}" "$tmp/l/wave_heights.csv"' "right wall moves down first"

# the fixed geometry is stored once: a linear run has no nodes series (post takes
# the mesh's with z + eta), a nonlinear one has it; float64 unless float32 is asked for
series_of() { h5ls "$1/results" 2> /dev/null | awk '{print $1}' | tr '\n' ' '; }
type_of() { h5dump -H -d "/results/$2" "$1" 2> /dev/null | awk '/DATATYPE/ {print $2; exit}'; }
check '! series_of "$tmp/l/results.h5" | grep -qw nodes && series_of "$tmp/l/results.h5" | grep -qw eta' \
  "a linear run writes no nodes series: $(series_of "$tmp/l/results.h5")"
check '! series_of "$tmp/l/results.h5" | grep -qw velocity && ! series_of "$tmp/l/results.h5" | grep -qw pressure && series_of "$tmp/l/results.h5" | grep -qw pressure_dynamic' \
  "a linear run writes pressure_dynamic, neither pressure nor velocity: $(series_of "$tmp/l/results.h5")"
check '[ "$(h5dump -a /format_version "$tmp/l/results.h5" | awk "/\(0\)/ {print \$2}")" = 3 ]' "results format_version 3"
check '[ "$(type_of "$tmp/l/results.h5" phi)" = H5T_IEEE_F64LE ]' "phi is float64 by default"
sed -e 's/^free_surface: linear.*/free_surface: nonlinear/' -e 's/  end: 1.0/  end: 0.05/' "$tmp/liquid.yaml" > "$tmp/nl.yaml"
"$bin/ukiyane-mesh" "$tmp/nl.yaml" -o "$tmp/n/mesh.h5" -q 2> "$tmp/err" || bad "nonlinear mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/n/mesh.h5" -o "$tmp/n/results.h5" > /dev/null 2> "$tmp/err" \
  || bad "nonlinear solve: $(cat "$tmp/err")"
check 'series_of "$tmp/n/results.h5" | grep -qw nodes && series_of "$tmp/n/results.h5" | grep -qw velocity' \
  "a nonlinear run writes nodes and velocity: $(series_of "$tmp/n/results.h5")"
awk '{ print } /^output:/ { print "  precision: float32" }' "$tmp/liquid.yaml" > "$tmp/f32.yaml"
"$bin/ukiyane-mesh" "$tmp/f32.yaml" -o "$tmp/f/mesh.h5" -q 2> "$tmp/err" || bad "float32 mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/f/mesh.h5" -o "$tmp/f/results.h5" > /dev/null 2> "$tmp/err" \
  || bad "float32 solve: $(cat "$tmp/err")"
check '[ "$(type_of "$tmp/f/results.h5" phi)" = H5T_IEEE_F32LE ] && [ "$(type_of "$tmp/f/results.h5" pressure_dynamic)" = H5T_IEEE_F32LE ]' \
  "output.precision float32: phi is $(type_of "$tmp/f/results.h5" phi)"
check '[ "$(type_of "$tmp/f/results.h5" time)" = H5T_IEEE_F64LE ] && [ "$(type_of "$tmp/f/results.h5" energy)" = H5T_IEEE_F64LE ]' \
  "time and energy stay float64"
"$bin/ukiyane-post" "$tmp/f/results.h5" --out "$tmp/f" -q 2> "$tmp/err" || bad "float32 post: $(cat "$tmp/err")"
# the same wave heights to float32's precision: within 1e-7 of the largest (plus the CSV's 10 digits)
check 'paste -d, "$tmp/l/wave_heights.csv" "$tmp/f/wave_heights.csv" | awk -F, "NR > 1 {
         for (i = 2; i <= 3; i++) { d = \$i - \$(i + 3); if (d < 0) d = -d; if (d > dmax) dmax = d;
                                    a = \$i < 0 ? -\$i : \$i; if (a > amax) amax = a } }
         END { exit !(amax > 0 && dmax <= 1e-7 * amax + 1e-12) }"' "float32 wave heights differ from float64 beyond 1e-7"

# roof only on the hydrostatic stand-in: a few hundred steps
sed -e 's/^  end: .*/  end: 2.0e-4/' -e 's/  interval: 0.02/  interval: 5.0e-5/' \
    scenes/rainwater-single-deck.yaml > "$tmp/roof.yaml"
"$bin/ukiyane-mesh" "$tmp/roof.yaml" -o "$tmp/r/mesh.h5" -q 2> "$tmp/err" || bad "roof mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/r/mesh.h5" -o "$tmp/r/results.h5" > "$tmp/r/solve.log" 2> "$tmp/err" \
  || bad "roof solve: $(cat "$tmp/err")"
check 'grep -q "roof       EDEM single-deck" "$tmp/r/solve.log"' "roof plan line"
check 'grep -q "hydrostatic stand-in (no BEM)" "$tmp/r/solve.log"' "hydrostatic scene runs no BEM"
check 'grep -q "seal       none (roof free to sway up to the rim gap of 0.02 m" "$tmp/r/solve.log"' "no seal in the plan"
check 'grep -q "^         roof: no seal; wall contacts: 0 events" "$tmp/r/solve.log"' \
  "roof summary line: $(grep "roof:" "$tmp/r/solve.log")"
"$bin/ukiyane-post" "$tmp/r/results.h5" --out "$tmp/r" --vtk "$tmp/r/vtk" -q 2> "$tmp/err" || bad "roof post: $(cat "$tmp/err")"
check '[ "$(head -1 "$tmp/r/roof_displacement.csv")" = "t (s),center_dx (m),center_dy (m),center_dz (m),rim_dx (m),rim_dy (m),rim_dz (m)" ]' \
  "roof_displacement.csv header: $(head -1 "$tmp/r/roof_displacement.csv" 2>/dev/null)"
check '[ -s "$tmp/r/vtk/roof.vtk.series" ]' "roof VTK series"
check '/usr/bin/python3 tests/support/vtk_check.py "$tmp/r/vtk/roof_0004.vtk" --cell-arrays bond_force,cell_kind --point-arrays displacement,velocity,force > /dev/null' \
  "roof VTK: particles with displacement, velocity, force; bonds as line cells with their force"

# liquid and roof coupled: the thesis's roof scene for 0.05 s, with a rim seal
sed -e 's/^  end: .*/  end: 0.05/' -e 's/^  interval: .*/  interval: 0.01/' \
    -e 's/^  rim_gap: .*/  rim_gap: 0.01\n  seal: {stiffness: 1.0e4, damping: 50.0, friction: 0.3}/' \
    scenes/seed-floating-roof.yaml > "$tmp/coupled.yaml"
"$bin/ukiyane-mesh" "$tmp/coupled.yaml" -o "$tmp/c/mesh.h5" -q 2> "$tmp/err" || bad "coupled mesh: $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/c/mesh.h5" -o "$tmp/c/results.h5" > "$tmp/c/solve.log" 2> "$tmp/err" \
  || bad "coupled solve: $(cat "$tmp/err")"
check 'grep -q "coupling   implicit" "$tmp/c/solve.log"' "coupled plan line"
check 'grep -q "seal       K = 10000 N/m^2, C = 50 N s/m^2, mu = 0.3 on [0-9]* rim particles (3 layers" "$tmp/c/solve.log"' \
  "seal plan line: $(grep -A1 "seal  " "$tmp/c/solve.log")"
check 'grep -Eq "^         roof: seal force max [0-9.e+-]+ N at t = [0-9.e+-]+ s; wall contacts: 0 events" "$tmp/c/solve.log"' \
  "coupled roof summary line: $(grep "roof:" "$tmp/c/solve.log")"
"$bin/ukiyane-post" "$tmp/c/results.h5" --out "$tmp/c" -q 2> "$tmp/err" || bad "coupled post: $(cat "$tmp/err")"
for f in profiles.png roof_displacement.png wave_heights.png; do
  check '[ "$(head -c 4 "$tmp/c/$f" | od -An -c | tr -d " ")" = "211PNG" ]' "coupled: $f is a PNG"
done
check '[ "$(wc -l < "$tmp/c/roof_displacement.csv")" -eq 7 ]' "coupled: 6 records of the roof displacement"
# displacements are from the roof at rest (the first record), not from its packing
check 'awk -F, "NR == 2 { for (i = 2; i <= NF; i++) if (\$i + 0 != 0) exit 1 }" "$tmp/c/roof_displacement.csv"' \
  "coupled: the roof displacement at t = 0 is 0: $(sed -n 2p "$tmp/c/roof_displacement.csv")"

# errors: not a case file; a time step above the roof's limit
echo "not hdf5" > "$tmp/bad.h5"
"$bin/ukiyane-solve" run "$tmp/bad.h5" -o "$tmp/bad/results.h5" > /dev/null 2> "$tmp/err"
check '[ $? -eq 1 ]' "bad case file: exit 1"
check '[ "$(wc -l < "$tmp/err")" -eq 1 ] && [ ! -e "$tmp/bad/results.h5" ]' "bad case file: one line, no output: $(cat "$tmp/err")"
sed -e 's/^  mass_damping: .*/  time_step: 1.0e-3/' scenes/rainwater-single-deck.yaml > "$tmp/dt.yaml"
"$bin/ukiyane-mesh" "$tmp/dt.yaml" -o "$tmp/dt/mesh.h5" -q
"$bin/ukiyane-solve" run "$tmp/dt/mesh.h5" -o "$tmp/dt/results.h5" > /dev/null 2> "$tmp/err"
check 'grep -q "roof.time_step: 0.001 s is above the roof.s stability limit" "$tmp/err"' "dt limit message: $(cat "$tmp/err")"
check '[ ! -e "$tmp/dt/results.h5" ]' "no results after a refused time step"

finish
