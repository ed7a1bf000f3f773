#!/usr/bin/env bash
# Usage: bash bench/nonlinear/accuracy.sh [BUILD_DIR]   (from the repository root)
#        UK_MEL_QUICK=1 bash bench/nonlinear/accuracy.sh [BUILD_DIR]
# Runs the nonlinear (MEL) accuracy study on the seed validation tank and
# writes docs/accuracy-nonlinear.md from four pieces:
#   bench/nonlinear/report-head.md    scheme text (hand-written)
#   bench/nonlinear/measured-0-3s.md  tables of the 0-3 s form   (UK_MEL_QUICK=1 regenerates it)
#   bench/nonlinear/report-10s.md     0-10 s analysis (hand-written, quotes the tables below)
#   bench/nonlinear/measured-0-10s.md tables of the 0-10 s form  (the default run regenerates it)
# 0-3 s form: 5 runs (sizes 0.2/0.15/0.12, dt 0.01, no smoothing).  0-10 s form:
# sizes 0.2/0.15/0.12 at dt 0.02, 0.15 at dt 0.04, 0.2 at half amplitude; about
# 10 min on 2 idle cores, 15-20 when the machine is shared.  UK_MEL_RESONANCE=1
# appends the long resonance run to the 0-10 s tables.  UK_MEL_TABLES=FILE takes
# the tables from FILE (output of `uk-bench-mel FILE [quick]`, run separately)
# instead of running (with UK_MEL_SERIES=PREFIX, the prefix that run was given,
# the frequency fit is added from PREFIX0..4.csv); UK_MEL_ASSEMBLE_ONLY=1 only
# re-assembles the report from the pieces.
set -euo pipefail
build="${1:-build}"
exe="$build/bin/uk-bench-mel"
if [ ! -x "$exe" ] && [ -z "${UK_MEL_ASSEMBLE_ONLY:-}${UK_MEL_TABLES:-}" ]; then
  echo "bench/nonlinear/accuracy.sh: $exe not found; build it first (cmake --build $build --target uk-bench-mel)" >&2
  exit 1
fi
if [ -n "${UK_MEL_QUICK:-}" ]; then
  form="0-3 s"; table=bench/nonlinear/measured-0-3s.md; heading="## Measured tables, 0-3 s"
else
  form="0-10 s"; table=bench/nonlinear/measured-0-10s.md; heading="## Measured tables, 0-10 s"
fi
if [ -z "${UK_MEL_ASSEMBLE_ONLY:-}" ]; then
tmp="$(mktemp)"
sdir="$(mktemp -d)"
series="${UK_MEL_SERIES:-$sdir/run}"
if [ -n "${UK_MEL_TABLES:-}" ]; then
  cp "$UK_MEL_TABLES" "$tmp"
else
  UK_MEL_SERIES="$series" OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}" OPENBLAS_NUM_THREADS=1 "$exe" "$tmp" ${UK_MEL_QUICK:+quick}
fi
if [ -z "${UK_MEL_QUICK:-}" ] && [ -f "${series}0.csv" ]; then
  {
    echo
    echo "Free-mode frequency fit (\`uk-bench-mel --fit\` on the series of runs 0-4): A(t) = a1 sin Wt + a2 cos Wt"
    echo "+ b1 sin wt + b2 cos wt, W = Omega fixed, w fitted, separately to A_lin and A_nl of each run; b = free-mode"
    echo "amplitude of the linear fit. The shift (w_nl - w_lin)/omega_1 is the amplitude-dependent (third-order)"
    echo "frequency change averaged over 0-10 s; shift/(k1 b)^2 should be independent of amplitude and mesh."
    echo
    "$exe" --fit "${series}"[0-4].csv
  } >> "$tmp"
fi
{
  echo "$heading"
  echo
  echo "$(nproc) cores of $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(date -u +%Y-%m-%d), load"
  echo "$(cut -d' ' -f1-3 /proc/loadavg) at the end; wall times are of a shared machine and vary by tens of per cent."
  echo "Regenerate: \`${UK_MEL_QUICK:+UK_MEL_QUICK=1 }bash bench/nonlinear/accuracy.sh BUILD_DIR\` (the $form form)."
  echo
  cat "$tmp"
} > "$table"
rm -rf "$tmp" "$sdir"
fi
{
  cat bench/nonlinear/report-head.md
  echo
  cat bench/nonlinear/measured-0-3s.md
  echo
  cat bench/nonlinear/report-10s.md
  echo
  [ -f bench/nonlinear/measured-0-10s.md ] && cat bench/nonlinear/measured-0-10s.md
} > docs/accuracy-nonlinear.md
echo "wrote $table and docs/accuracy-nonlinear.md"
