#!/usr/bin/env bash
# Build the libFuzzer targets (the scene reader, the excitation table, the K-NET and
# PEER readers; Debian's clang, ASan + UBSan) and run each for a while from the
# example scenes and records (docs/testing.md, "Fuzzing").
# Usage: bash fuzz/run.sh [BUILD_DIR] [SECONDS]   (defaults: build-fuzz 30)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-build-fuzz}"
seconds="${2:-30}"
cc="${CLANG:-clang}"
command -v "$cc" > /dev/null || { echo "fuzz: needs clang (Debian packages clang libclang-rt-14-dev)" >&2; exit 1; }
mkdir -p "$out/corpus-scene" "$out/corpus-excite" "$out/corpus-motion"
flags=(-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -std=c11 -D_GNU_SOURCE
       -Isolver/core/base -Isolver/core/input)
lib=(solver/core/base/uk_error.c solver/core/input/uk_scene.c solver/core/input/uk_scene_yaml.c
     solver/core/input/uk_excite.c solver/core/input/uk_motion.c)
for t in scene excite motion; do
  "$cc" "${flags[@]}" "fuzz/fuzz_$t.c" "${lib[@]}" -lcyaml -lyaml -lm -o "$out/fuzz_$t"
done
cp scenes/*.yaml "$out/corpus-scene/"
cp scenes/records/*.csv "$out/corpus-excite/" 2> /dev/null || true
cp scenes/records/*.knet scenes/records/*.at2 "$out/corpus-motion/" 2> /dev/null || true
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in scene excite motion; do
  echo "fuzz: $t for $seconds s"
  rc=0
  (cd "$out" && "./fuzz_$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=1024 \
     -artifact_prefix="./crash-$t-" "corpus-$t" > "fuzz_$t.log" 2>&1) || rc=$?
  tail -1 "$out/fuzz_$t.log"
  if [ "$rc" -ne 0 ] || ls "$out"/crash-"$t"-* > /dev/null 2>&1; then
    tail -30 "$out/fuzz_$t.log" >&2
    echo "fuzz: $t crashed; inputs in $out/crash-$t-*" >&2
    exit 1
  fi
done
echo "fuzz: no crash"
