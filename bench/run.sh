#!/usr/bin/env bash
# Usage: bash bench/run.sh [BUILD_DIR]   (from the repository root; `make bench`)
# Times BEM assembly, LU factorisation, solve and a plain dgemm for N = 500 .. 8000
# and writes docs/performance.md.  Takes a few minutes on 2 cores.
set -euo pipefail
build="${1:-build}"
exe="$build/bin/uk-bench-bem"
if [ ! -x "$exe" ]; then
  echo "bench/run.sh: $exe not found; build it first (cmake --build $build --target bench)" >&2
  exit 1
fi
"$exe" docs/performance.md "${UK_BENCH_SIZES:-500,1000,2000,4000,8000}"
echo "wrote docs/performance.md"
