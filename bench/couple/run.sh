#!/bin/bash
# Writes docs/coupling-results.md from bench_couple's cases.  Run from the
# repository root: bash bench/couple/run.sh [path/to/bench_couple] [out.md]
set -euo pipefail
bin=${1:-build/bin/bench_couple}
out=${2:-docs/coupling-results.md}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# UK_CPL_BUDGET: wall-time budget (s) per 20 s stability run, 0 = none; a cut
# run states the simulated time it reached.
budget=${UK_CPL_BUDGET:-0}
# independent parts in parallel (2 cores)
( "$bin" threshold > "$tmp/1.md" && "$bin" frequency > "$tmp/2.md" && "$bin" multirate > "$tmp/3.md" ) &
( "$bin" light > "$tmp/0.md" ) &
( "$bin" stability header 20 > "$tmp/4.md" && "$bin" stability a 20 "$budget" >> "$tmp/4.md" ) &
( "$bin" stability b 20 "$budget" > "$tmp/5.md" && "$bin" stability c 20 "$budget" >> "$tmp/5.md" ) &
wait
cat "$tmp/5.md" >> "$tmp/4.md"; echo >> "$tmp/4.md"
{
  echo "# Coupling results"
  echo
  echo "Written by \`bench/couple/run.sh\` (\`bench_couple\`, bench/couple/) on $(nproc) cores shared with other work,"
  echo "so wall times are indicative. The scheme is described in docs/coupling.md."
  echo
  cat "$tmp/0.md" "$tmp/2.md" "$tmp/1.md" "$tmp/4.md" "$tmp/3.md"
  echo
  # sections measured by hand, kept as a piece of their own
  cat "$(dirname "$0")/by-hand.md"
} > "$out"
echo "wrote $out"
