#!/usr/bin/env bash
# Build the libFuzzer targets (the scene reader, the excitation table, the K-NET and
# PEER readers, the case reader, the results reader; Debian's clang, ASan + UBSan) and
# run each for a while from the example scenes and records and from the smallest case
# and results files the project's writers make (docs/testing.md, "Fuzzing").
# Usage: bash fuzz/run.sh [BUILD_DIR] [SECONDS] [TARGET...]   (defaults: build-fuzz 30, every target)
#        FUZZ_RUNS=N stops each target after N inputs (or SECONDS, whichever comes first)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-build-fuzz}"
seconds="${2:-30}"
shift $(( $# < 2 ? $# : 2 ))
[ $# -gt 0 ] || set -- scene excite motion case results
targets=("$@")
cc="${CLANG:-clang}"
command -v "$cc" > /dev/null || { echo "fuzz: needs clang (Debian packages clang libclang-rt-14-dev)" >&2; exit 1; }
for t in "${targets[@]}"; do
  case "$t" in scene|excite|motion|case|results) ;; *) echo "fuzz: no target '$t' (scene excite motion case results)" >&2; exit 2;; esac
done
mkdir -p "$out"/corpus-{scene,excite,motion,case,results}
flags=(-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -std=c11 -D_GNU_SOURCE
       -Isolver/core/base -Isolver/core/input)
lib=(solver/core/base/uk_error.c solver/core/input/uk_scene.c solver/core/input/uk_scene_yaml.c
     solver/core/input/uk_excite.c solver/core/input/uk_motion.c)
# the case and results readers (one source, two targets) against Debian's libhdf5 (not
# instrumented), and the program that writes their seeds
h5=(-Isolver/core/io -Isolver/core/case $(pkg-config --cflags hdf5))
h5lib=(solver/core/io/uk_h5io_*.c solver/core/case/uk_mesh.c solver/core/case/uk_roof.c solver/core/base/uk_error.c
       $(pkg-config --libs hdf5) -lm)
for t in "${targets[@]}"; do
  case "$t" in
    case) "$cc" "${flags[@]}" "${h5[@]}" fuzz/fuzz_h5.c "${h5lib[@]}" -o "$out/fuzz_case";;
    results) "$cc" "${flags[@]}" "${h5[@]}" -DUK_FUZZ_RESULTS fuzz/fuzz_h5.c "${h5lib[@]}" -o "$out/fuzz_results";;
    *) "$cc" "${flags[@]}" "fuzz/fuzz_$t.c" "${lib[@]}" -lcyaml -lyaml -lm -o "$out/fuzz_$t";;
  esac
done
"$cc" -g -O1 -std=c11 -D_GNU_SOURCE -Isolver/core/base "${h5[@]}" fuzz/fuzz_h5_seed.c "${h5lib[@]}" -o "$out/fuzz_h5_seed"
"$out/fuzz_h5_seed" "$out/corpus-case/seed-case.h5" "$out/corpus-results/seed-results.h5"
cp scenes/*.yaml "$out/corpus-scene/"
cp scenes/records/*.csv "$out/corpus-excite/" 2> /dev/null || true
cp scenes/records/*.knet scenes/records/*.at2 "$out/corpus-motion/" 2> /dev/null || true
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# the HDF5 targets write each input to a file: on a memory file system when there is one
[ -d /dev/shm ] && [ -w /dev/shm ] && export TMPDIR=/dev/shm
for t in "${targets[@]}"; do
  echo "fuzz: $t for $seconds s"
  rc=0
  # the HDF5 targets (docs/testing.md): libhdf5 itself leaks a few hundred bytes opening some
  # damaged files, and asks malloc for sizes read from damaged bytes (as without ASan: NULL,
  # and HDF5 fails); their inputs are whole files (the seeds 7 and 23 kB)
  asan=detect_leaks=1 len=8192
  case "$t" in case|results) asan=detect_leaks=0:allocator_may_return_null=1 len=32768;; esac
  (cd "$out" && ASAN_OPTIONS=$asan "./fuzz_$t" -max_total_time="$seconds" -runs="${FUZZ_RUNS:--1}" -max_len=$len -timeout=10 \
     -rss_limit_mb=2048 -artifact_prefix="./crash-$t-" "corpus-$t" > "fuzz_$t.log" 2>&1) || rc=$?
  tail -1 "$out/fuzz_$t.log"
  if [ "$rc" -ne 0 ] || ls "$out"/crash-"$t"-* > /dev/null 2>&1; then
    tail -30 "$out/fuzz_$t.log" >&2
    echo "fuzz: $t crashed; inputs in $out/crash-$t-*" >&2
    exit 1
  fi
done
echo "fuzz: no crash"
