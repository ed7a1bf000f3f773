# Shared by the tests/cli_*.sh scripts (sourced): $bin (the build's programs),
# $tmp (a scratch folder removed on exit) and the tally: ok, bad MESSAGE,
# check COMMAND MESSAGE; `finish` prints the counts and sets the exit status.
set -uo pipefail
bin="${UK_BIN_DIR:?UK_BIN_DIR not set}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
ok()  { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }
check() { if eval "$1"; then ok; else bad "$2"; fi; }
finish() { echo "$passed passed, $failed failed"; [ $failed -eq 0 ]; }

# mesh_fails SCENE OUT EXPECTED: ukiyane-mesh SCENE -o OUT fails with exit 1 and
# one line on stderr holding EXPECTED, and leaves neither OUT, OUT.tmp nor an
# empty folder for it behind (4 tallies).
mesh_fails() {
  local scene=$1 out=$2 want=$3 rc
  "$bin/ukiyane-mesh" "$scene" -o "$out" > /dev/null 2> "$tmp/mesh_fails.err"
  rc=$?
  [ $rc -eq 1 ] && ok || bad "exit status $rc for: $want"
  grep -qF "$want" "$tmp/mesh_fails.err" && ok || bad "message lacks '$want': $(cat "$tmp/mesh_fails.err")"
  [ "$(wc -l < "$tmp/mesh_fails.err")" -eq 1 ] && ok || bad "not one line: $(cat "$tmp/mesh_fails.err")"
  [ ! -e "$out" ] && [ ! -e "$out.tmp" ] && { [ "$(dirname "$out")" = "$tmp" ] || [ ! -e "$(dirname "$out")" ]; } && ok ||
    bad "output written despite the error: $want"
}
