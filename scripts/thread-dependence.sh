#!/usr/bin/env bash
# How the results depend on the thread counts (docs/testing.md, "Thread count"):
# two scenes, each run with OpenMP threads 1 and 2 (OpenBLAS 1) and with
# OpenBLAS threads 1 and 2 (OpenMP 1); over all series of /results, how many
# values differ by more than a relative 1e-12, 1e-9 and 1e-6 (h5diff -p).
# Usage: bash scripts/thread-dependence.sh BUILD_DIR
set -euo pipefail
build="${1:?usage: scripts/thread-dependence.sh BUILD_DIR}"
bin="$build/bin"
command -v h5diff > /dev/null || { echo "needs h5diff (Debian package hdf5-tools)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed -e 's/^  end: .*/  end: 1.0/' scenes/seed-validation.yaml > "$tmp/linear.yaml"
sed -e 's/^  end: .*/  end: 0.1/' -e 's/^  interval: .*/  interval: 0.01/' scenes/seed-floating-roof.yaml > "$tmp/roof.yaml"
run() { # scene omp blas
  OMP_NUM_THREADS=$2 OPENBLAS_NUM_THREADS=$3 "$bin/ukiyane-solve" run "$tmp/$1/mesh.h5" -o "$tmp/$1/o$2b$3.h5" -q
}
values() { # file: the number of values in /results
  h5dump -H -g /results "$1" | grep -o 'DATASPACE  SIMPLE { ( [0-9, ]* )' | grep -o '[0-9][0-9, ]*' |
    awk -F', ' '{p = 1; for (i = 1; i <= NF; i++) p *= $i; n += p} END {print n}'
}
differ() { # a b p: values of /results differing by more than relative p
  { h5diff -r -p "$3" "$1" "$2" /results /results || true; } | awk '/differences found/ {n += $1} END {print n + 0}'
}
echo "| scene | threads varied | values | > 1e-12 | > 1e-9 | > 1e-6 |"
echo "|---|---|---:|---:|---:|---:|"
for s in linear roof; do
  "$bin/ukiyane-mesh" "$tmp/$s.yaml" -o "$tmp/$s/mesh.h5" -q
  run $s 1 1; run $s 2 1; run $s 1 2
  for cmp in "OpenMP 1 -> 2:o2b1" "OpenBLAS 1 -> 2:o1b2"; do
    other="$tmp/$s/${cmp#*:}.h5"
    row="| $s | ${cmp%%:*} | $(values "$tmp/$s/o1b1.h5") |"
    for p in 1e-12 1e-9 1e-6; do row="$row $(differ "$tmp/$s/o1b1.h5" "$other" $p) |"; done
    echo "$row"
  done
done
