#!/bin/bash
# Writes docs/coupling-results.md from bench_couple's cases.  Run from the
# repository root: bash bench/couple/run.sh [path/to/bench_couple] [out.md]
set -euo pipefail
bin=${1:-build/bin/bench_couple}
out=${2:-docs/coupling-results.md}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# two independent halves in parallel (2 cores)
( "$bin" threshold > "$tmp/1.md" && "$bin" frequency > "$tmp/2.md" && "$bin" multirate > "$tmp/3.md" ) &
"$bin" stability > "$tmp/4.md"
wait
{
  echo "# Coupling results"
  echo
  echo "Written by \`bench/couple/run.sh\` (\`bench_couple\`, bench/couple/) on $(nproc) cores shared with other work,"
  echo "so wall times are indicative. The scheme is described in docs/coupling.md."
  echo
  cat "$tmp/2.md" "$tmp/1.md" "$tmp/4.md" "$tmp/3.md"
} > "$out"
echo "wrote $out"
