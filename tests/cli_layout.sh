#!/usr/bin/env bash
# The layout of docs/conventions.md, checked: which core folder may include
# which, no include cycle between modules, no source file over 1000 lines,
# third-party headers only in their adapters.
set -uo pipefail
cd "$(dirname "$0")/.."
fail=0
core=solver/core

# allowed[folder] = the core folders its files may include (itself always)
declare -A allowed=(
  [base]=""
  [input]="base"
  [case]="base"
  [io]="base case"
  [bem]="base case"
  [liquid]="base case bem input"
  [roof]="base case"
  [couple]="base case bem liquid roof input"
  [run]="base case io bem liquid roof couple input"
)
declare -A folder_of
for d in "${!allowed[@]}"; do
  for h in "$core/$d"/*.h; do [ -e "$h" ] && folder_of[$(basename "$h")]=$d; done
done
for d in "${!allowed[@]}"; do
  for f in "$core/$d"/*.[ch]; do
    [ -e "$f" ] || continue
    while read -r inc; do
      to=${folder_of[$inc]:-}
      [ -z "$to" ] && continue
      [ "$to" = "$d" ] && continue
      case " ${allowed[$d]} " in
        *" $to "*) ;;
        *) echo "layout: $f includes $inc ($to/), which $d/ may not include"; fail=1 ;;
      esac
    done < <(grep -o '^#include "[^"]*"' "$f" | sed 's/#include "\(.*\)"/\1/')
  done
done

# numerical modules read no scene: only input/ and run/ include uk_scene.h
for f in $(grep -l '#include "uk_scene.h"' $core/*/*.[ch]); do
  case "$f" in $core/input/*|$core/run/*) ;; *) echo "layout: $f includes uk_scene.h (numerical modules take resolved options)"; fail=1 ;; esac
done

# no include cycle between modules: a.c includes b.h while b.c includes a.h
for c in $core/*/*.c solver/verify/*.c mesher/lib/*.c post/lib/*.c study/lib/*.c; do
  a=$(basename "$c" .c)
  for inc in $(grep -o '^#include "[^"]*\.h"' "$c" | sed 's/#include "\(.*\)\.h"/\1/'); do
    [ "$inc" = "$a" ] && continue
    for bc in $(ls $core/*/"$inc".c solver/verify/"$inc".c mesher/lib/"$inc".c post/lib/"$inc".c study/lib/"$inc".c 2>/dev/null); do
      if grep -q "^#include \"$a.h\"" "$bc"; then echo "layout: include cycle $a <-> $inc"; fail=1; fi
    done
  done
done

# no source file over 1000 lines
for f in $(find solver mesher post study -name '*.[ch]'); do
  n=$(wc -l < "$f")
  [ "$n" -gt 1000 ] && { echo "layout: $f has $n lines (at most 1000)"; fail=1; }
done

# third-party headers behind their one adapter
check_adapter() { # header allowed-path-regex
  for f in $(grep -rl "#include <$1" solver mesher post study --include=*.c --include=*.h); do
    echo "$f" | grep -Eq "$2" || { echo "layout: $f includes <$1> outside its adapter"; fail=1; }
  done
}
check_adapter hdf5 "^solver/core/io/"
check_adapter gmshc "^mesher/lib/uk_gmsh.c$"
check_adapter lapacke "^solver/core/base/uk_dense.c$"
check_adapter suitesparse/ "^solver/core/base/uk_sparse.c$"
check_adapter arpack/ "^solver/core/base/uk_eigs.c$"
check_adapter cyaml "^solver/core/input/uk_scene_yaml.c$"
check_adapter plplot "^post/lib/uk_plot.c$"
check_adapter yaml.h "^solver/core/input/uk_scene_yaml.c$|^study/lib/uk_study_yaml.c$"
check_adapter json-c/ "^study/lib/uk_study_json.c$"

if [ $fail -eq 0 ]; then echo "layout: 1 passed, 0 failed"; else echo "layout: 0 passed, 1 failed"; fi
exit $fail
