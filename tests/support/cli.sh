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
