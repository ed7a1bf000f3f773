#!/usr/bin/env bash
# Usage: bash bench/couple/light_cases.sh [BUILD_DIR] [WORK_DIR]   (from the repository root)
# Light roofs through the command line, as a user meets them: cylinder R 0.5 m,
# depth 0.5 m, mesh 0.06 m, a limp one-layer plate (r 0.02 m, E 1e4 Pa,
# thickness 0.01 m), a two-cycle Hann-windowed sine burst at 0.85 Hz
# (0.05 m/s^2) along x, then free ringing for 10 s in all.
#  1. The four cases of issue 13 (no seal): f1 from the zero crossings of a
#     probe under the roof at x = 0.4 m after t = 3 s, against the limp-roof
#     theory (docs/coupling.md section 9; the values are test_theory's).
#  2. The wave height at the wall in a 1 cm rim gap against the roofless tank
#     (a sealed 0.5 kg/m^2 roof): the peak |eta| of a probe at (0.5, 0), with
#     the gap one sliver across and with mesh.gap_size 0.01.
# Prints two Markdown tables (about 6 min on one core).
set -euo pipefail
build="${1:-build}"
work="${2:-out/light-cases}"
bin="$build/bin"
mkdir -p "$work"
# the burst: a(t) = A sin(2 pi f t) sin^2(pi t / T), T = 2 / f
python3 "$(dirname "$0")/../../scripts/burst.py" --frequency 0.85 --amplitude 0.05 --cycles 2 --step 0.005 -o "$work/burst.csv"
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
    - {name: ${4:-wall}, x: ${5:-0.5}, y: 0.0}
$3
EOF
}
plate() { # density, rim gap
  echo "roof: {type: plate, particle_radius: 0.02, density: $1, layers: 1, rim_gap: $2,
       material: {young: 1.0e4, poisson: 0.3, thickness: 0.01}}"
}
run() { # name -> mesh, solve, post in $work/name
  "$bin/ukiyane-mesh" "$work/$1.yaml" -o "$work/$1/mesh.h5" > "$work/$1.mesh.log"
  "$bin/ukiyane-solve" run "$work/$1/mesh.h5" -o "$work/$1/results.h5" > "$work/$1/solve.log" 2>&1 || true
  if [ -f "$work/$1/results.h5" ]; then "$bin/ukiyane-post" "$work/$1/results.h5" --out "$work/$1" > /dev/null; fi
}
# m_s = mass / footprint: 441 particles (full cover, r < 0.5 m) or 437 (r < 0.49 m) of 3.351e-5 m^3
echo "| case (no seal) | m_s (kg/m²) | f1 (Hz), zero crossings after 3 s | theory (Hz) | difference |"
echo "|---|---|---|---|---|"
for c in "full-37.6 1998.3 0 0.87065" "full-0.38 20.19 0 0.93211" "gap-5.8 298.7 0.01 0.92298" "gap-0.39 20.09 0.01 0.93213"; do
  set -- $c
  scene "$1" "size: 0.06" "$(plate "$2" "$3")" p04 0.4
  run "$1"
  if [ ! -f "$work/$1/wave_heights.csv" ]; then
    echo "| $1 | | $(tail -1 "$work/$1/solve.log") | $4 | |"; continue
  fi
  ms=$(grep -o 'mass [0-9.e+-]* kg' "$work/$1.mesh.log" | awk -v g="$3" '{ printf "%.3g", $2 / (3.14159265 * (0.5 - g) ^ 2) }')
  awk -F, -v th="$4" -v name="$1" -v ms="$ms" 'NR > 1 && $1 >= 3 { t[n] = $1; y[n++] = $2; s += $2 }
    END { m = s / n; k = 0; for (i = 1; i < n; i++) { a = y[i - 1] - m; b = y[i] - m;
            if (a < 0 && b >= 0) { z[k++] = t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a) } }
          f = (k - 1) / (z[k - 1] - z[0]); printf "| %s | %s | %.5f | %.5f | %+.2f %% |\n", name, ms, f, th, 100 * (f / th - 1) }' \
    "$work/$1/wave_heights.csv"
done
echo
# 0.5 kg/m^2: one layer of r = 0.02 m spheres at density 25.75 kg/m^3 (437 particles over r < 0.49 m)
roof='roof: {type: plate, particle_radius: 0.02, density: 25.75, layers: 1, rim_gap: 0.01,
       material: {young: 1.0e4, poisson: 0.3, thickness: 0.01}, seal: {stiffness: 1.0e4}}'
scene roofless "size: 0.06" ""
scene sliver "size: 0.06" "$roof"
scene resolved "size: 0.06, gap_size: 0.01" "$roof"
echo "| mesh (1 cm gap, sealed roof) | mesh nodes | roof m_s (kg/m²) | peak wall elevation (m) | against the roofless tank | wall (s) |"
echo "|---|---|---|---|---|---|"
ref=""
for name in roofless sliver resolved; do
  t0=$(date +%s.%N)
  run "$name"
  nodes=$(sed -n 's/^  mesh *\([0-9]*\) nodes.*/\1/p' "$work/$name.mesh.log")
  peak=$(awk -F, 'NR > 1 { v = $2 < 0 ? -$2 : $2; if (v > m) m = v } END { printf "%.5e", m }' "$work/$name/wave_heights.csv")
  wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
  ms=$([ "$name" = roofless ] && echo "—" || grep -o 'mass [0-9.e+-]* kg' "$work/$name.mesh.log" | head -1 | awk '{ printf "%.3g", $2 / (3.14159265 * 0.49 * 0.49) }')
  [ -z "$ref" ] && ref=$peak
  rel=$(awk -v p="$peak" -v r="$ref" 'BEGIN { printf "%+.2f %%", 100 * (p / r - 1) }')
  case $name in roofless) sizes="0.06 m, no roof" ;; resolved) sizes="0.06 m, gap_size 0.01 m" ;; *) sizes="0.06 m" ;; esac
  echo "| $sizes | ${nodes:-?} | $ms | $peak | $rel | $wall |"
done
