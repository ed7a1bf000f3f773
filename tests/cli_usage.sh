#!/usr/bin/env bash
# The command-line conventions of the three programs (GNU): --help on stdout
# with every command and option, exit 0; --version from CMakeLists.txt's
# project version; usage errors on stderr prefixed with the program's name
# (not its path), exit 2; runtime errors exit 1.
source "$(dirname "$0")/support/cli.sh"

# run PROGRAM ARGS...: stdout in $tmp/out, stderr in $tmp/err, status in $rc
run() { "$bin/$1" "${@:2}" > "$tmp/out" 2> "$tmp/err"; rc=$?; }
first_err() { head -1 "$tmp/err"; }

version=$(sed -n 's/^project(ukiyane VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
check '[ -n "$version" ]' "the project version in CMakeLists.txt"
for p in ukiyane-mesh ukiyane-solve ukiyane-post ukiyane-study; do
  for opt in --help -h; do
    run $p $opt
    check '[ $rc -eq 0 ] && [ ! -s "$tmp/err" ] && head -1 "$tmp/out" | grep -q "^usage: $p "' \
      "$p $opt: exit 0, usage on stdout (rc $rc: $(head -1 "$tmp/out") $(first_err))"
  done
  for opt in --version -V; do
    run $p $opt
    check '[ $rc -eq 0 ] && [ ! -s "$tmp/err" ] && [ "$(wc -l < "$tmp/out")" -eq 1 ] &&
           grep -Eq "^$p \(ukiyane\) ${version//./\\.}( \(git [^ ()]+\))?\$" "$tmp/out"' \
      "$p $opt: one line '$p (ukiyane) $version [(git ...)]' (rc $rc: $(cat "$tmp/out") $(first_err))"
  done
  # an unknown option: the program's name, not its path; nothing on stdout
  case $p in
    ukiyane-solve) args=(run x.h5 -o y.h5 --bogus) pre="$p: run" ;;
    ukiyane-study) args=(run x.yaml -o y --bogus) pre="$p: run" ;;
    *) args=(--bogus x) pre=$p ;;
  esac
  run $p "${args[@]}"
  check '[ $rc -eq 2 ] && [ "$(first_err)" = "$pre: unrecognized option '"'"'--bogus'"'"'" ] && [ ! -s "$tmp/out" ]' \
    "$p ${args[*]}: exit 2, '$pre: unrecognized option' (rc $rc: $(first_err))"
done

# --help names every long option of the program's option tables (and the commands)
help_has_options() { # PROGRAM SOURCE...
  local p=$1 missing="" opts
  "$bin/$p" --help > "$tmp/help"
  opts=$(cat "${@:2}" | grep -o '{"[a-z-]*", *[a-z_]*_argument' | sed 's/{"\([a-z-]*\)".*/\1/')
  for o in $opts; do
    grep -q -- "--$o\b" "$tmp/help" || missing="$missing --$o"
  done
  check '[ -n "$opts" ] && [ -z "$missing" ]' "$p --help misses:$missing (options found: $(echo $opts))"
}
help_has_options ukiyane-mesh mesher/ukiyane-mesh.c
help_has_options ukiyane-solve solver/ukiyane-solve.c solver/solve_run.c solver/ukiyane-solve-verify.c
help_has_options ukiyane-post post/ukiyane-post.c
help_has_options ukiyane-study study/ukiyane-study.c
"$bin/ukiyane-solve" --help > "$tmp/help"
check 'grep -q "^usage: ukiyane-solve run MESH.h5" "$tmp/help" && grep -q "^usage: ukiyane-solve verify SCENE" "$tmp/help"' \
  "ukiyane-solve --help: the usage of run and of verify"
# the case file is mesh.h5, as make writes it, in every doc and message
named=$(grep -rl 'case\.h5' README.md docs mesher/*.c solver/*.c post/*.c 2>/dev/null | tr '\n' ' ')
check '[ -z "$named" ]' "files naming the case file case.h5 (make writes mesh.h5): $named"

# ukiyane-solve: no command, an unknown one, the commands' --help
run ukiyane-solve
check '[ $rc -eq 2 ] && [ "$(first_err)" = "ukiyane-solve: missing the command (run or verify)" ] &&
       grep -q "^usage: ukiyane-solve COMMAND" "$tmp/err" && [ ! -s "$tmp/out" ]' \
  "no command: exit 2 and the usage on stderr (rc $rc: $(first_err))"
run ukiyane-solve frobnicate
check '[ $rc -eq 2 ] && [ "$(first_err)" = "ukiyane-solve: unknown command '"'"'frobnicate'"'"' (expected run or verify)" ]' \
  "unknown command: exit 2 (rc $rc: $(first_err))"
run ukiyane-solve --bogus
check '[ $rc -eq 2 ] && first_err | grep -q "^ukiyane-solve: unrecognized option '"'"'--bogus'"'"'"' \
  "unknown option before the command: exit 2 (rc $rc: $(first_err))"
for cmd in run verify; do
  run ukiyane-solve $cmd --help
  check '[ $rc -eq 0 ] && [ ! -s "$tmp/err" ] && head -1 "$tmp/out" | grep -q "^usage: ukiyane-solve $cmd "' \
    "$cmd --help: exit 0, its usage on stdout (rc $rc: $(first_err))"
done

# usage errors: exit 2, one line naming the problem, prefixed with the program (and command)
usage_error() { # EXPECTED-FIRST-LINE PROGRAM ARGS...
  local want=$1; shift
  run "$@"
  check '[ $rc -eq 2 ] && [ "$(first_err)" = "$want" ] && [ ! -s "$tmp/out" ]' \
    "$* : exit 2 and '$want' (rc $rc: $(first_err))"
}
usage_error "ukiyane-solve: verify: unrecognized option '--bogus'" ukiyane-solve verify --bogus x.yaml
usage_error "ukiyane-solve: verify: option '--refine' requires an argument" ukiyane-solve verify x.yaml --refine
usage_error "ukiyane-solve: verify: --refine expects 1..6 meshes, got \"9\"" ukiyane-solve verify x.yaml --refine=9
usage_error "ukiyane-solve: verify: missing the scene file" ukiyane-solve verify
usage_error "ukiyane-solve: run: option '--quiet' takes no argument" ukiyane-solve run x.h5 -o y.h5 --quiet=1
usage_error "ukiyane-solve: run: option '-o' requires an argument" ukiyane-solve run x.h5 -o
usage_error "ukiyane-solve: run: unrecognized option '-z'" ukiyane-solve run x.h5 -o y.h5 -z
usage_error "ukiyane-solve: run: missing -o RESULTS.h5" ukiyane-solve run x.h5
usage_error "ukiyane-mesh: missing the scene file" ukiyane-mesh
usage_error "ukiyane-mesh: missing -o OUT/mesh.h5" ukiyane-mesh scenes/seed-validation.yaml
usage_error "ukiyane-mesh: option '--scale' requires an argument" ukiyane-mesh scenes/seed-validation.yaml --scale
usage_error "ukiyane-post: ambiguous option '--vt'" ukiyane-post x.h5 --vt d
usage_error "ukiyane-post: expected one .h5 file" ukiyane-post --vtk d

# runtime errors: exit 1, one line
run ukiyane-solve run "$tmp/none.h5" -o "$tmp/r/results.h5"
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && first_err | grep -q "^ukiyane-solve: " && [ ! -e "$tmp/r" ]' \
  "run on a missing case file: exit 1, one line, no output (rc $rc: $(cat "$tmp/err"))"
run ukiyane-mesh "$tmp/none.yaml" -o "$tmp/m/mesh.h5"
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && first_err | grep -q "^ukiyane-mesh: "' \
  "mesh of a missing scene: exit 1, one line (rc $rc: $(cat "$tmp/err"))"
run ukiyane-solve verify "$tmp/none.yaml"
check '[ $rc -eq 1 ] && first_err | grep -q "^ukiyane-solve: "' "verify of a missing scene: exit 1 (rc $rc: $(first_err))"

# the solver does not load the mesher: verify is ukiyane-solve-verify beside it
check '! ldd "$bin/ukiyane-solve" | grep -q libgmsh' "ukiyane-solve links no gmsh ($(ldd "$bin/ukiyane-solve" | grep -o 'libgmsh[^ ]*'))"
mkdir -p "$tmp/alone" && cp "$bin/ukiyane-solve" "$tmp/alone/"
"$tmp/alone/ukiyane-solve" verify "$tmp/none.yaml" > "$tmp/out" 2> "$tmp/err"; rc=$?
check '[ $rc -eq 1 ] && [ "$(first_err)" = "ukiyane-solve: verify: cannot run $tmp/alone/ukiyane-solve-verify: No such file or directory" ]' \
  "verify without ukiyane-solve-verify beside the solver: exit 1, naming it (rc $rc: $(first_err))"

finish
