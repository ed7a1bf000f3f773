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

# study_results_stamp OUT EXCEPT: "CASE INODE MTIME" of every case's results.h5 in the
# study folder OUT but case EXCEPT, one line each (to show a rerun left them untouched).
study_results_stamp() {
  local c
  for c in $(cat "$1/cases.list"); do
    [ "$c" = "$2" ] || stat -c "$c %i %y" "$1/cases/$c/results.h5"
  done
}

# study_rerun_done OUT EXCEPT BEFORE: after a rerun of the study folder OUT that was to
# redo case EXCEPT only: the other cases' results.h5 are those of the stamp file BEFORE
# (study_results_stamp), and `ukiyane-study status OUT` says every case is done (2 tallies).
study_rerun_done() {
  local n rc
  n=$(wc -l < "$1/cases.list")
  study_results_stamp "$1" "$2" > "$tmp/rerun_done.after"
  cmp -s "$3" "$tmp/rerun_done.after" && [ "$(wc -l < "$tmp/rerun_done.after")" -eq $((n - 1)) ] && ok ||
    bad "the other cases' results.h5 changed (inode, mtime): $(diff "$3" "$tmp/rerun_done.after" | head -3)"
  "$bin/ukiyane-study" status "$1" > "$tmp/rerun_done.status" 2>&1
  rc=$?
  [ $rc -eq 0 ] && grep -q "^$n cases: $n done, 0 failed" "$tmp/rerun_done.status" && ok ||
    bad "status after the rerun: not all done (rc $rc): $(tail -1 "$tmp/rerun_done.status")"
}
