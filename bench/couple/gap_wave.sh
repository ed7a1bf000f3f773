#!/usr/bin/env bash
# Usage: bash bench/couple/gap_wave.sh [BUILD_DIR] [WORK_DIR]   (from the repository root)
# The wave height at the wall in a 1 cm rim gap against the roofless tank:
# cylinder R 0.5 m, depth 0.5 m, a sealed 0.5 kg/m^2 limp plate, a two-cycle
# Hann-windowed sine burst at 0.85 Hz (0.05 m/s^2) along x, 10 s; the peak
# |eta| of a probe at the wall (0.5, 0) over the run, at 0.06 m elements with
# the gap one sliver across and with mesh.gap_size 0.01 (one element across).
# Prints a Markdown table (about 5 min on one core).
set -euo pipefail
build="${1:-build}"
work="${2:-out/gap-wave}"
bin="$build/bin"
mkdir -p "$work"
# the burst: a(t) = A sin(2 pi f t) sin^2(pi t / T), T = 2 / f
awk 'BEGIN { f = 0.85; A = 0.05; T = 2 / f; pi = atan2(0, -1); print "# t (s), a (m/s^2)";
             for (i = 0; i <= 400; i++) { t = T * i / 400; printf "%.6f %.8e\n", t, A * sin(2 * pi * f * t) * sin(pi * t / T)^2 } }' \
  > "$work/burst.csv"
scene() { # name, mesh keys, roof section
  cat > "$work/$1.yaml" <<EOF
tank: {shape: cylinder, radius: 0.5, liquid_depth: 0.5, height: 1.0}
liquid: {density: 1000.0, damping: 0.0}
mesh: {$2}
excitation: {type: table, axis: x, file: burst.csv}
time: {end: 10.0, step: 0.01}
output:
  interval: 0.02
  probes:
    - {name: wall, x: 0.5, y: 0.0}
$3
EOF
}
# 0.5 kg/m^2: one layer of r = 0.02 m spheres at density 25.75 kg/m^3 (437 particles over r < 0.49 m)
roof='roof: {type: plate, particle_radius: 0.02, density: 25.75, layers: 1, rim_gap: 0.01,
       material: {young: 1.0e4, poisson: 0.3, thickness: 0.01}, seal: {stiffness: 1.0e4}}'
scene roofless "size: 0.06" ""
scene sliver "size: 0.06" "$roof"
scene resolved "size: 0.06, gap_size: 0.01" "$roof"
echo "| mesh | mesh nodes | roof m_s (kg/m²) | peak wall elevation (m) | against the roofless tank | wall (s) |"
echo "|---|---|---|---|---|---|"
ref=""
for name in roofless sliver resolved; do
  t0=$(date +%s.%N)
  "$bin/ukiyane-mesh" "$work/$name.yaml" -o "$work/$name/mesh.h5" > "$work/$name.mesh.log"
  nodes=$(sed -n 's/^  mesh *\([0-9]*\) nodes.*/\1/p' "$work/$name.mesh.log")
  "$bin/ukiyane-solve" run "$work/$name/mesh.h5" -o "$work/$name/results.h5" > "$work/$name/solve.log"
  "$bin/ukiyane-post" "$work/$name/results.h5" --out "$work/$name" > /dev/null
  peak=$(awk -F, 'NR > 1 { v = $2 < 0 ? -$2 : $2; if (v > m) m = v } END { printf "%.5e", m }' "$work/$name/wave_heights.csv")
  wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
  ms=$([ "$name" = roofless ] && echo "—" || grep -o 'mass [0-9.e+-]* kg' "$work/$name.mesh.log" | head -1 | awk '{ printf "%.3g", $2 / (3.14159265 * 0.49 * 0.49) }')
  [ -z "$ref" ] && ref=$peak
  rel=$(awk -v p="$peak" -v r="$ref" 'BEGIN { printf "%+.2f %%", 100 * (p / r - 1) }')
  sizes=$([ "$name" = resolved ] && echo "0.06 m, gap_size 0.01 m" || echo "0.06 m")
  echo "| $sizes | ${nodes:-?} | $ms | $peak | $rel | $wall |"
done
