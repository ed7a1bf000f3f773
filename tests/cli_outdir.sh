#!/usr/bin/env bash
# A program that fails leaves no empty output folder behind: the folders it
# created are removed again if empty (a file size limit stands in for a full
# disk, so that each fails after creating its folder); a folder it did not
# create stays, and so does one with anything in it.
source "$(dirname "$0")/support/cli.sh"

sed -e 's/^  end: .*/  end: 0.1/' -e 's/  surface_size: 0.03 .*/  surface_size: 0.06/' scenes/seed-validation.yaml \
  > "$tmp/v.yaml"
full() { # LIMIT_KB PROGRAM ARGS...: rc in $rc
  (ulimit -f "$1"; trap '' XFSZ; exec "${@:2}") > /dev/null 2> "$tmp/err"; rc=$?
}

full 16 "$bin/ukiyane-mesh" "$tmp/v.yaml" -o "$tmp/m/new/mesh.h5" -q
check '[ $rc -eq 1 ] && [ ! -e "$tmp/m" ]' "a failed mesh leaves its folders: $(find "$tmp/m" 2>&1) $(cat "$tmp/err")"
mkdir -p "$tmp/kept"
full 16 "$bin/ukiyane-mesh" "$tmp/v.yaml" -o "$tmp/kept/new/mesh.h5" -q
check '[ -d "$tmp/kept" ] && [ ! -e "$tmp/kept/new" ]' "a failed mesh: the folder it did not create stays, its own goes"

"$bin/ukiyane-mesh" "$tmp/v.yaml" -o "$tmp/c/mesh.h5" -q 2> "$tmp/err" || bad "mesh: $(cat "$tmp/err")"
full 16 "$bin/ukiyane-solve" run "$tmp/c/mesh.h5" -o "$tmp/s/new/results.h5" -q
check '[ $rc -eq 1 ] && [ ! -e "$tmp/s" ]' "a failed solve leaves its folders: $(find "$tmp/s" 2>&1) $(cat "$tmp/err")"
"$bin/ukiyane-solve" run "$tmp/c/mesh.h5" -o "$tmp/c/results.h5" -q 2> "$tmp/err" || bad "solve: $(cat "$tmp/err")"
full 0 "$bin/ukiyane-post" "$tmp/c/results.h5" --out "$tmp/p/new" -q
check '[ $rc -eq 1 ] && [ ! -e "$tmp/p" ]' "a failed post leaves its folders: $(find "$tmp/p" 2>&1) $(cat "$tmp/err")"
full 0 "$bin/ukiyane-post" "$tmp/c/mesh.h5" --vtk "$tmp/pv/new" -q
check '[ $rc -eq 1 ] && [ ! -e "$tmp/pv" ]' "a failed post --vtk leaves its folders: $(find "$tmp/pv" 2>&1) $(cat "$tmp/err")"
# a folder with something in it stays
mkdir -p "$tmp/busy" && touch "$tmp/busy/note"
full 16 "$bin/ukiyane-solve" run "$tmp/c/mesh.h5" -o "$tmp/busy/results.h5" -q
check '[ -e "$tmp/busy/note" ]' "a failed solve removed what it did not write"

finish
