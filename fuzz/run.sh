#!/usr/bin/env bash
# Build the libFuzzer targets (the scene reader, the excitation table, the K-NET and
# PEER readers, the case and results readers; Debian's clang, ASan + UBSan) and run each for a while from the
# example scenes and records (docs/testing.md, "Fuzzing").
# Usage: bash fuzz/run.sh [BUILD_DIR] [SECONDS]   (defaults: build-fuzz 30)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-build-fuzz}"
seconds="${2:-30}"
cc="${CLANG:-clang}"
command -v "$cc" > /dev/null || { echo "fuzz: needs clang (Debian packages clang libclang-rt-14-dev)" >&2; exit 1; }
bin="${UK_BIN_DIR:-build/bin}"
[ -x "$bin/ukiyane-mesh" ] && [ -x "$bin/ukiyane-solve" ] \
  || { echo "fuzz: needs the built tools in $bin for the HDF5 seeds (make build, or UK_BIN_DIR=...)" >&2; exit 1; }
mkdir -p "$out/corpus-scene" "$out/corpus-excite" "$out/corpus-motion" "$out/corpus-h5"
flags=(-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -std=c11 -D_GNU_SOURCE
       -Isolver/core/base -Isolver/core/input)
lib=(solver/core/base/uk_error.c solver/core/input/uk_scene.c solver/core/input/uk_scene_yaml.c
     solver/core/input/uk_excite.c solver/core/input/uk_motion.c)
for t in scene excite motion; do
  "$cc" "${flags[@]}" "fuzz/fuzz_$t.c" "${lib[@]}" -lcyaml -lyaml -lm -o "$out/fuzz_$t"
done
# the case and results readers, against Debian's libhdf5 (not instrumented)
"$cc" "${flags[@]}" -Isolver/core/io -Isolver/core/case $(pkg-config --cflags hdf5) fuzz/fuzz_h5.c \
  solver/core/io/uk_h5io_*.c solver/core/case/uk_mesh.c solver/core/case/uk_roof.c solver/core/base/uk_error.c \
  $(pkg-config --libs hdf5) -lm -o "$out/fuzz_h5"
# its seeds: a case file and a results file of a small box tank
printf '%s\n' "tank: {shape: box, length: 1.0, width: 0.4, liquid_depth: 0.3, height: 0.5}" \
  "mesh: {size: 0.15}" "excitation: {type: sine, axis: x, amplitude: 0.05, frequency: 1.0}" \
  "time: {end: 0.04, step: 0.01}" "output: {interval: 0.02}" > "$out/seed-h5.yaml"
"$bin/ukiyane-mesh" "$out/seed-h5.yaml" -o "$out/corpus-h5/mesh.h5" -q
"$bin/ukiyane-solve" run "$out/corpus-h5/mesh.h5" -o "$out/corpus-h5/results.h5" -q
cp scenes/*.yaml "$out/corpus-scene/"
cp scenes/records/*.csv "$out/corpus-excite/" 2> /dev/null || true
cp scenes/records/*.knet scenes/records/*.at2 "$out/corpus-motion/" 2> /dev/null || true
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in scene excite motion h5; do
  echo "fuzz: $t for $seconds s"
  rc=0
  # the HDF5 target (docs/testing.md): libhdf5 itself leaks a few hundred bytes opening some
  # damaged files, and asks malloc for sizes read from damaged bytes (as without ASan: NULL,
  # and HDF5 fails); its inputs are whole files (the results seed ~0.8 MB)
  asan=detect_leaks=1 len=8192
  [ "$t" = h5 ] && asan=detect_leaks=0:allocator_may_return_null=1 len=1000000
  (cd "$out" && ASAN_OPTIONS=$asan "./fuzz_$t" -max_total_time="$seconds" -max_len=$len -timeout=10 \
     -rss_limit_mb=2048 -artifact_prefix="./crash-$t-" "corpus-$t" > "fuzz_$t.log" 2>&1) || rc=$?
  tail -1 "$out/fuzz_$t.log"
  if [ "$rc" -ne 0 ] || ls "$out"/crash-"$t"-* > /dev/null 2>&1; then
    tail -30 "$out/fuzz_$t.log" >&2
    echo "fuzz: $t crashed; inputs in $out/crash-$t-*" >&2
    exit 1
  fi
done
echo "fuzz: no crash"
