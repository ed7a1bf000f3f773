#!/usr/bin/env bash
# Install the Debian packages ukiyane needs, when they are missing.
# Usage: scripts/install-deps.sh [--check]
#   --check  only report what is missing (exit 1 if anything is).
# A need with several providers is checked as a capability, not a package:
# the tests need a python3 (Debian's, UK_PYTHON) that imports vtk, which
# python3-vtk9 and python3-paraview both give (they conflict: installing one
# removes the other).  Nothing is installed that would remove an installed
# package: apt-get simulates first, and a removal stops the script.
set -euo pipefail
python="${UK_PYTHON:-/usr/bin/python3}"

packages=(
  cmake make gcc pkg-config            # build
  libgmsh-dev                          # mesher (gmsh C API)
  libcyaml-dev libyaml-dev             # scene and study files
  libjson-c-dev                        # ukiyane-study collect: the cases' summary.json
  libhdf5-dev                          # case and results files
  hdf5-tools                           # h5dump, h5diff: scripts/roofed-frequency.py (make bench), tests/cli_summary.sh, scripts/thread-dependence.sh
  liblapacke-dev libopenblas-dev       # dense LU for the BEM
  libsuitesparse-dev libarpack2-dev    # the linear roof: sparse Cholesky (CHOLMOD), Lanczos modes (ARPACK)
  libcmocka-dev                        # unit tests
  libplplot-dev plplot-driver-cairo    # PNG plots
  python3                              # scripts, benchmarks
  clang libclang-rt-14-dev             # libFuzzer targets (fuzz/run.sh)
  # the Slurm backend's test: a single-node Slurm (tests/support/slurm.sh,
  # tests/cli_slurm.sh, docs/slurm-harness.md).  slurm-wlm gives slurmctld,
  # slurmd and the client commands; munge authenticates them.  Their
  # postinst scripts start no daemon where invoke-rc.d may not (no systemd);
  # the test harness starts and stops its own.
  slurm-wlm munge
  procps                               # pgrep, ps: the Slurm harness checks no daemon outlives it
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# tests read VTK files back with VTK's own reader: any provider of "import vtk" will do
if ! "$python" -c 'import vtk' > /dev/null 2>&1; then
  missing+=(python3-vtk9)
fi

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "${1:-}" = "--check" ]; then
  echo "ukiyane: missing Debian packages: ${missing[*]}" >&2
  exit 1
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "ukiyane: these Debian packages are needed and missing: ${missing[*]}" >&2
  echo "ukiyane: run as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# what apt would remove to install them: nothing, or stop
removed=$(apt-get -s install --no-install-recommends "${missing[@]}" | sed -n 's/^Remv \([^ ]*\).*/\1/p' | tr '\n' ' ')
if [ -n "$removed" ]; then
  echo "ukiyane: installing ${missing[*]} would remove the installed package(s) ${removed% }; nothing installed" >&2
  echo "ukiyane: install what is missing by hand (for VTK's python: python3-vtk9, or python3-paraview, which also gives it)" >&2
  exit 1
fi
echo "ukiyane: installing Debian packages: ${missing[*]}"
apt-get install -y -qq --no-install-recommends "${missing[@]}"
