#!/usr/bin/env bash
# Install the Debian packages ukiyane needs, when they are missing.
# Usage: scripts/install-deps.sh [--check]
#   --check  only report what is missing (exit 1 if anything is).
set -euo pipefail

packages=(
  cmake make gcc pkg-config            # build
  libgmsh-dev                          # mesher (gmsh C API)
  libcyaml-dev libyaml-dev             # scene files
  libhdf5-dev                          # case and results files
  liblapacke-dev libopenblas-dev       # dense LU for the BEM
  libsuitesparse-dev libarpack2-dev    # the linear roof: sparse Cholesky (CHOLMOD), Lanczos modes (ARPACK)
  libcmocka-dev                        # unit tests
  libplplot-dev plplot-driver-cairo    # PNG plots
  python3 python3-vtk9                 # tests read VTK files back with VTK's own reader
  hdf5-tools                           # h5diff: scripts/thread-dependence.sh
  clang libclang-rt-14-dev             # libFuzzer targets (fuzz/run.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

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

echo "ukiyane: installing Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
