#!/usr/bin/env bash
# ukiyane-study against hostile output folders and damaged study folders
# (docs/studies.md): each is refused in one line, or read as what it is, and
# nothing is half written.  No case runs here: the folders' files are made by
# hand (tests/cli_study.sh runs the example study).
source "$(dirname "$0")/support/cli.sh"
study="$bin/ukiyane-study"
base=$PWD/studies/tank-farm-base.yaml
printf 'study:\n  base: %s\n  vary:\n    - key: time.end\n      values: [0.5, 1.0]\n' "$base" > "$tmp/small.yaml"

# ---- the output folder ------------------------------------------------------
# a relative OUT under a current folder with a space: the Makefile names OUT by its absolute path
mkdir -p "$tmp/a b"
(cd "$tmp/a b" && "$study" cases "$tmp/small.yaml" -o out) > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -qF "a b/out: expected an output folder without spaces" "$tmp/err" && [ -z "$(ls "$tmp/a b")" ]' \
  "a relative OUT in a folder with a space: one line, nothing written (rc $rc): $(cat "$tmp/err")"
# OUT an existing file: refused before anything is written beside it
echo keep > "$tmp/afile"
"$study" cases "$tmp/small.yaml" -o "$tmp/afile" > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -qF "afile: exists and is not a folder" "$tmp/err" && [ "$(cat "$tmp/afile")" = keep ] && [ -z "$(ls "$tmp" | grep tmp)" ]' \
  "OUT an existing file: refused, left as it was (rc $rc): $(cat "$tmp/err")"
# ---- damaged study folders: status and collect -----------------------------
out=$tmp/out
"$study" cases "$tmp/small.yaml" -o "$out" > /dev/null 2>&1
check '[ $? -eq 0 ] && [ "$(cat "$out/cases.list" | tr "\n" " ")" = "0.5 1.0 " ]' "cases: the two cases' folder"
# valgrind when there is one: an empty status file was read as an uninitialised line
vg=""
command -v valgrind > /dev/null && vg="valgrind -q --error-exitcode=9"
: > "$out/cases/0.5/status"
$vg "$study" status "$out" > "$tmp/status" 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -Eq "^0.5 +pending" "$tmp/status" && [ ! -s "$tmp/err" ]'   "an empty status file: pending (rc $rc): $(cat "$tmp/status" "$tmp/err")"
rm "$out/cases/0.5/status"
# a damaged Slurm jobs file: its lines are ignored, not allocated for (it said "out of memory")
mkdir -p "$out/slurm"
printf '12 9223372036854775807\ngarbage\n13\n14 x-y\n-5 1\n15 2-\n16 -9223372036854775807-4\n' > "$out/slurm/jobs"
"$study" status "$out" > "$tmp/status" 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -q "^2 cases: 0 done" "$tmp/status" && [ ! -s "$tmp/err" ]' \
  "a damaged slurm/jobs: status reads the cases (rc $rc): $(cat "$tmp/status" "$tmp/err")"
rm -r "$out/slurm"
finish
