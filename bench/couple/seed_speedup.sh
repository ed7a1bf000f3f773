#!/usr/bin/env bash
# Usage: bash bench/couple/seed_speedup.sh [BUILD_DIR] [LINEAR_RUNS] [EDEM_RUNS] [--callgrind]
# (from the repository root; by hand, not part of `make bench`)
# The seed roof scene (scenes/seed-floating-roof.yaml, 1.5 s) with roof.model: linear and
# roof.model: edem, one thread: the CPU time (user + sys of /usr/bin/time) of each
# `ukiyane-solve run`, LINEAR_RUNS (default 5) and EDEM_RUNS (default 2) runs, interleaved,
# and the ratio of the EDEM's fastest run to the linear roof's slowest and of the medians.
# With --callgrind, also the linear run's instruction count (valgrind --tool=callgrind,
# deterministic; about two minutes), its profile kept as BUILD_DIR/seed-linear.callgrind
# (`callgrind_annotate --inclusive=yes BUILD_DIR/seed-linear.callgrind` for the parts).
# EDEM runs take 17-25 CPU s each.
set -euo pipefail
build="${1:-build}"
n_lin="${2:-5}"
n_edem="${3:-2}"
cg="${4:-}"
bin="$build/bin"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
for m in linear edem; do
  sed "s/^roof:/roof:\n  model: $m/" scenes/seed-floating-roof.yaml > "$tmp/$m.yaml"
  "$bin/ukiyane-mesh" "$tmp/$m.yaml" -o "$tmp/$m.h5" -q 2> /dev/null
done
cpu() { # CPU s of one run of model $1
  /usr/bin/time -f '%U %S' -o "$tmp/t" "$bin/ukiyane-solve" run "$tmp/$1.h5" -o "$tmp/r-$1.h5" -q
  awk '{printf "%.2f\n", $1 + $2}' "$tmp/t"
}
: > "$tmp/lin"
: > "$tmp/edem"
for ((k = 0; k < n_lin || k < n_edem; k++)); do
  if ((k < n_lin)); then cpu linear >> "$tmp/lin"; fi
  if ((k < n_edem)); then cpu edem >> "$tmp/edem"; fi
done
median() { sort -g "$1" | awk '{v[NR] = $1} END {print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2)}'; }
echo "load average (1, 5, 15 min): $(cut -d' ' -f1-3 /proc/loadavg)"
echo "linear CPU s: $(sort -g "$tmp/lin" | tr '\n' ' ')(median $(median "$tmp/lin"))"
echo "edem CPU s:   $(sort -g "$tmp/edem" | tr '\n' ' ')(median $(median "$tmp/edem"))"
awk -v e="$(sort -g "$tmp/edem" | head -1)" -v l="$(sort -g "$tmp/lin" | tail -1)" \
    -v me="$(median "$tmp/edem")" -v ml="$(median "$tmp/lin")" \
    'BEGIN {printf "speed-up: %.1fx (fastest EDEM / slowest linear), %.1fx (medians)\n", e / l, me / ml}'
if [ "$cg" = --callgrind ]; then
  valgrind --tool=callgrind --callgrind-out-file="$build/seed-linear.callgrind" "$bin/ukiyane-solve" run "$tmp/linear.h5" \
    -o "$tmp/r-cg.h5" -q 2>&1 | awk '/Collected/ {print "callgrind, linear run: " $NF " instructions"}'
fi
