#!/usr/bin/env bash
# Every symbol the project's libraries export carries the uk_ prefix (design
# notes, section 6), so the libraries can be linked into anything.
set -euo pipefail
build="$(dirname "${UK_BIN_DIR:?UK_BIN_DIR not set}")"
libs=("$build/solver/libukiyane.a" "$build/mesher/libukmesher.a" "$build/post/libukpost.a" "$build/study/libukstudy.a")
for l in "${libs[@]}"; do
  [ -f "$l" ] || { echo "FAIL: library $l not built"; exit 1; }
done
bad=$(nm -g --defined-only "${libs[@]}" 2>/dev/null | awk 'NF == 3 && $2 ~ /^[TDRBC]$/ {print $3}' | grep -v '^uk_' || true)
if [ -n "$bad" ]; then
  echo "FAIL: exported symbols without the uk_ prefix:"
  echo "$bad"
  exit 1
fi
n=$(nm -g --defined-only "${libs[@]}" | awk 'NF == 3 && $2 ~ /^[TDRBC]$/' | wc -l)
echo "all $n exported symbols carry the uk_ prefix"
echo "1 passed, 0 failed"
