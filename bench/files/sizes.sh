#!/usr/bin/env bash
# Usage: bash bench/files/sizes.sh [BUILD_DIR] [OUT.md]   (from the repository root; `make bench`)
# The sizes of what a run writes: results.h5 and the VTK folder of
# scenes/seed-validation.yaml and scenes/seed-floating-roof.yaml, with
# output.precision float64 (the default) and float32, mesh -> solve -> post
# as `make run` does (post's defaults: about 100 float32 VTK frames); then,
# for seed-validation's float64 run, the bytes of each results series, the
# VTK folder with post's --vtk-double and --vtk-every 1, and results.h5
# repacked with shuffle + deflate at levels 1, 4, 6 (h5repack), the
# measurement that chose the writer's level.  Writes OUT.md (default docs/file-sizes.md).  About
# three minutes on 2 cores.  A build that does not know output.precision
# (before it existed) gets n/a in the float32 rows, one without post's
# --vtk-every and --vtk-double n/a in their rows.
set -euo pipefail
build="${1:-build}"
out="${2:-docs/file-sizes.md}"
bin="$build/bin"
for p in ukiyane-mesh ukiyane-solve ukiyane-post; do
  [ -x "$bin/$p" ] || { echo "bench/files/sizes.sh: $bin/$p not found; build first (make build)" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"

mb() { awk -v b="$1" 'BEGIN { printf "%.1f", b / 1e6 }'; }
rows=""
for scene in seed-validation seed-floating-roof; do
  for prec in float64 float32; do
    d="$tmp/$scene-$prec"
    mkdir -p "$d"
    # the scene with output.precision set (the copy keeps the original's name in its title)
    awk -v p="$prec" '{ print } /^output:/ && p == "float32" { print "  precision: float32" }' \
      "scenes/$scene.yaml" > "$d/$scene.yaml"
    if ! "$bin/ukiyane-mesh" "$d/$scene.yaml" -o "$d/mesh.h5" -q 2> "$d/err"; then
      if grep -q "output.precision" "$d/err"; then # a build from before the key
        rows+="| $scene | $prec | n/a | n/a | n/a | n/a |"$'\n'
        continue
      fi
      cat "$d/err" >&2
      exit 1
    fi
    "$bin/ukiyane-post" "$d/mesh.h5" --vtk "$d/vtk" -q # mesh.vtk (and roof.vtk), as `make run`'s mesh stage
    s0=$(date +%s.%N)
    "$bin/ukiyane-solve" run "$d/mesh.h5" -o "$d/results.h5" > "$d/solve.log"
    s1=$(date +%s.%N)
    "$bin/ukiyane-post" "$d/results.h5" --out "$d" --vtk "$d/vtk" -q
    s2=$(date +%s.%N)
    h5=$(stat -c %s "$d/results.h5")
    vtk=$(du -sb "$d/vtk" | cut -f1)
    rows+="| $scene | $prec | $(mb "$h5") | $(mb "$vtk") | $(mb $((h5 + vtk))) | $(awk -v a="$s0" -v b="$s1" -v c="$s2" 'BEGIN { printf "%.1f / %.1f", b - a, c - b }') |"$'\n'
  done
done

# seed validation, float64: where results.h5's bytes are (each series' logical and allocated bytes)
src="$tmp/seed-validation-float64/results.h5"
per=""
for ds in $(h5ls "$src/results" | awk '$2 == "Dataset" {print $1}'); do
  read -r logical allocated < <(h5ls -v "$src/results/$ds" | awk '/Storage:/ {print $2, $5}')
  per+="| $ds | $(mb "$logical") | $(mb "$allocated") |"$'\n'
done
# the VTK folder of the same results with post's options (a build without them: n/a)
frames=""
for opts in "" "--vtk-double" "--vtk-every 1" "--vtk-every 1 --vtk-double"; do
  v="$tmp/vtk-opts"
  rm -rf "$v"
  # shellcheck disable=SC2086 # the options are words
  if "$bin/ukiyane-post" "$src" --vtk "$v" $opts -q 2> /dev/null; then
    n=$(ls "$v" | grep -c '^surface_[0-9]*\.vtk$')
    frames+="| ${opts:-(default)} | $n | $(mb "$(du -sb "$v" | cut -f1)") | $(awk -v b="$(stat -c %s "$v/surface_0000.vtk")" 'BEGIN { printf "%.0f", b / 1e3 }') |"$'\n'
  else
    frames+="| $opts | n/a | n/a | n/a |"$'\n'
  fi
done

levels=""
for l in 1 4 6; do
  t0=$(date +%s.%N)
  h5repack -f SHUF -f "GZIP=$l" "$src" "$tmp/repack-$l.h5"
  t1=$(date +%s.%N)
  levels+="| $l | $(mb "$(stat -c %s "$tmp/repack-$l.h5")") | $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') |"$'\n'
done

{
  echo "# File sizes"
  echo
  echo "Written by \`bash bench/files/sizes.sh $build $out\` (\`make bench\`) on $(getconf _NPROCESSORS_ONLN) cores,"
  echo "$(date -u +%Y-%m-%d), with $("$bin/ukiyane-solve" --version)."
  echo "Each scene runs mesh -> solve -> post as \`make run\` does (binary legacy VTK),"
  echo "with \`output.precision\` float64 (the default) and float32. MB = 10^6 bytes;"
  echo "vtk/ is the whole folder \`make run\` writes: mesh.vtk (and roof.vtk), then post's surface"
  echo "and roof frames with post's defaults (the table of post's options below shows them)."
  echo
  echo "| scene | precision | results.h5 (MB) | vtk/ (MB) | total (MB) | solve / post (s) |"
  echo "|---|---|---|---|---|---|"
  printf "%s" "$rows"
  echo
  echo "Seed validation, float64: the series of results.h5 (MB of the values, and on disk after"
  echo "shuffle + deflate):"
  echo
  echo "| series | values (MB) | on disk (MB) |"
  echo "|---|---|---|"
  printf "%s" "$per"
  echo
  echo "Seed validation, float64: vtk/ written by \`ukiyane-post results.h5 --vtk DIR [options]\`"
  echo "(surface frames; kB = 10^3 bytes):"
  echo
  echo "| options | surface frames | vtk/ (MB) | one frame (kB) |"
  echo "|---|---|---|---|"
  printf "%s" "$frames"
  echo
  echo "The deflate level: seed-validation's float64 results.h5 repacked with"
  echo "\`h5repack -f SHUF -f GZIP=L\` (every dataset, the chunks as written):"
  echo
  echo "| level | results.h5 (MB) | h5repack time (s) |"
  echo "|---|---|---|"
  printf "%s" "$levels"
} > "$out"
echo "wrote $out"
