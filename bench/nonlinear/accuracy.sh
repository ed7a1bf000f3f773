#!/usr/bin/env bash
# Usage: bash bench/nonlinear/accuracy.sh [BUILD_DIR]   (from the repository root)
# Runs the nonlinear (MEL) accuracy study on the seed validation tank (three
# mesh sizes, two time steps, smoothing off/on, 0-10 s; long resonance at the
# seed amplitude) and writes docs/accuracy-nonlinear.md: the text in
# bench/nonlinear/report-head.md followed by the measured tables.
# About 10 minutes on 2 idle cores (20+ when the machine is shared).
set -euo pipefail
build="${1:-build}"
exe="$build/bin/uk-bench-mel"
if [ ! -x "$exe" ]; then
  echo "bench/nonlinear/accuracy.sh: $exe not found; build it first (cmake --build $build --target uk-bench-mel)" >&2
  exit 1
fi
tmp="$(mktemp)"
OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}" OPENBLAS_NUM_THREADS=1 "$exe" "$tmp" ${UK_MEL_QUICK:+quick}
{
  cat bench/nonlinear/report-head.md
  echo
  echo "## Measured tables"
  echo
  echo "$(nproc) cores of $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(date -u +%Y-%m-%d); wall times are"
  echo "of a shared machine and vary by tens of per cent."
  echo
  cat "$tmp"
} > docs/accuracy-nonlinear.md
rm -f "$tmp"
echo "wrote docs/accuracy-nonlinear.md"
