#!/usr/bin/env bash
# scripts/install-deps.sh against stubs of dpkg-query, apt-get, id and python3:
# a python3 that imports vtk (ParaView's) satisfies the VTK need without
# python3-vtk9; an install that would remove a package stops before apt
# installs anything, naming the package; otherwise the missing ones install.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
stub="$tmp/bin"
mkdir -p "$stub"
# dpkg-query -W -f=... PKG: installed unless PKG is in $MISSING
cat > "$stub/dpkg-query" <<'S'
#!/bin/sh
for p in $MISSING; do [ "$p" = "$3" ] && exit 1; done
printf 'install ok installed'
S
# apt-get: logs its calls; a simulation prints $SIM (Inst/Remv lines)
cat > "$stub/apt-get" <<'S'
#!/bin/sh
echo "apt-get $*" >> "$LOG"
[ "$1" = "-s" ] && printf '%b' "$SIM"
exit 0
S
printf '#!/bin/sh\necho 0\n' > "$stub/id"
printf '#!/bin/sh\nexit 0\n' > "$tmp/python-vtk"     # imports vtk
printf '#!/bin/sh\nexit 1\n' > "$tmp/python-novtk"   # does not
chmod +x "$stub"/* "$tmp"/python-*

fail() { echo "cli_deps: $*" >&2; exit 1; }
deps() { # $1 python stub, $2 missing packages, $3 simulation output; sets rc, out
  : > "$tmp/log"
  set +e
  out=$(PATH="$stub:$PATH" UK_PYTHON="$tmp/$1" MISSING="$2" SIM="$3" LOG="$tmp/log" bash scripts/install-deps.sh 2>&1)
  rc=$?
  set -e
}

# 1. ParaView's python gives vtk: nothing to install, apt never called
deps python-vtk "" ""
[ "$rc" -eq 0 ] || fail "paraview case: rc $rc ($out)"
[ ! -s "$tmp/log" ] || fail "paraview case: apt called: $(cat "$tmp/log")"

# 2. no vtk, and python3-vtk9 would remove python3-paraview: stop, name it, install nothing
deps python-novtk "" "Inst python3-vtk9 (9.1.0)\nRemv python3-paraview [5.11.0]\n"
[ "$rc" -eq 1 ] || fail "conflict case: rc $rc, expected 1 ($out)"
grep -q "would remove the installed package(s) python3-paraview" <<< "$out" || fail "conflict case: message: $out"
! grep -q "apt-get install -y" "$tmp/log" || fail "conflict case: apt installed: $(cat "$tmp/log")"

# 3. no vtk, nothing removed: python3-vtk9 and the missing package install
deps python-novtk "libcmocka-dev" "Inst libcmocka-dev (1.1.7)\nInst python3-vtk9 (9.1.0)\n"
[ "$rc" -eq 0 ] || fail "install case: rc $rc ($out)"
grep -q "apt-get install -y -qq --no-install-recommends libcmocka-dev python3-vtk9" "$tmp/log" ||
  fail "install case: apt calls: $(cat "$tmp/log")"

# 4. --check reports what is missing and installs nothing
out=$(PATH="$stub:$PATH" UK_PYTHON="$tmp/python-novtk" MISSING="" LOG="$tmp/log" bash scripts/install-deps.sh --check 2>&1) && fail "check case: rc 0"
grep -q "missing Debian packages: python3-vtk9" <<< "$out" || fail "check case: $out"
echo "cli_deps: 4 cases passed"
