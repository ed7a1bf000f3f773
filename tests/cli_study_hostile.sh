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
# OUT a symbolic link to a folder with a space: the Slurm tasks name OUT by its real path
mkdir -p "$tmp/c d" && ln -s "$tmp/c d" "$tmp/link"
"$study" cases "$tmp/small.yaml" -o "$tmp/link/out" > /dev/null 2>&1
"$study" run "$tmp/small.yaml" -o "$tmp/link/out" --backend slurm > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -qF "c d/out has a space" "$tmp/err" && [ ! -e "$tmp/c d/out/slurm" ]' \
  "--backend slurm into a link to a folder with a space: refused before submitting (rc $rc): $(cat "$tmp/err")"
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
# (not on a sanitizer build, which valgrind cannot run and which checks memory itself)
vg=""
command -v valgrind > /dev/null && ! ldd "$study" | grep -q libasan && vg="valgrind -q --error-exitcode=9"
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
# two runs of one OUT at once: the second is refused (it ran the same cases alongside)
if command -v flock > /dev/null; then
  (exec 9> "$out/cases.lock"; flock 9; exec sleep 30) > /dev/null 2>&1 & holder=$! # sleep holds the lock
  for i in $(seq 1 50); do flock -n "$out/cases.lock" true || break; sleep 0.1; done
  "$study" run "$tmp/small.yaml" -o "$out" > /dev/null 2> "$tmp/err"
  rc=$?
  kill $holder; wait $holder 2> /dev/null
  check '[ $rc -eq 1 ] && [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q "cases is being written by another run" "$tmp/err" && [ ! -e "$out/cases/0.5/status" ]' \
    "a second run of a locked OUT: refused, no case started (rc $rc): $(cat "$tmp/err")"
fi
# collect: a case named "case" (the header's first column) has its own values (it had the
# header's); a damaged summary.json leaves its case out
cp scenes/records/synthetic-ew.knet "$tmp/r,\"q.knet"
printf 'study:\n  base: %s\n  vary:\n    - key: excitation.components[0].file\n      values: [%s, "r,\\"q.knet"]\n      names: [case, q]\n' \
  "$base" "$PWD/scenes/records/synthetic-ew.knet" > "$tmp/csv.yaml"
"$study" cases "$tmp/csv.yaml" -o "$tmp/csv" > /dev/null 2> "$tmp/err"
check '[ $? -eq 0 ]' "cases of csv.yaml: $(cat "$tmp/err")"
for c in case q; do
  echo "done 1.5" > "$tmp/csv/cases/$c/status"
  echo '{"periods": {"T": [2.5]}, "contact_line": {"max": {"value": 0.3, "time": 1.0, "angle_deg": 5.0}}}' > "$tmp/csv/cases/$c/summary.json"
done
"$study" collect "$tmp/csv" > /dev/null 2> "$tmp/err"
rc=$?
python3 - "$tmp/csv/study.csv" > "$tmp/csv.txt" 2>&1 <<'PY'
import csv, sys
rows = {r["case"]: r for r in csv.DictReader(open(sys.argv[1]))}
want = {"case": ("case", "single-deck"), "q": ("q", "single-deck")}
got = {k: (r["excitation.components[0].file"], r["roof_type"]) for k, r in rows.items()}
print("ok" if got == want else "%r, expected %r" % (got, want))
PY
check '[ $rc -eq 0 ] && [ "$(cat "$tmp/csv.txt")" = ok ]' "study.csv of a case named case (rc $rc): $(cat "$tmp/csv.txt" "$tmp/err")"
# a values.tsv without a case's line: its row has empty value fields, the columns stay in place
grep -v "^q	" "$tmp/csv/values.tsv" > "$tmp/values" && cp "$tmp/values" "$tmp/csv/values.tsv"
"$study" collect "$tmp/csv" > /dev/null 2> "$tmp/err"
got=$(python3 -c 'import csv, sys; r = {r["case"]: r for r in csv.DictReader(open(sys.argv[1]))}["q"]; print(repr(r["excitation.components[0].file"]), r["roof_type"])' "$tmp/csv/study.csv" 2>&1)
check '[ "$got" = "'"''"' single-deck" ]' "a case missing from values.tsv: empty fields in place: $got $(cat "$tmp/err")"
printf '{"periods": {"T": [2.5]}, "contact_line": {"max": {"val' > "$tmp/csv/cases/q/summary.json"
"$study" collect "$tmp/csv" > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 1 ] && grep -q "left out q: failed: .*summary.json: cannot read it as JSON" "$tmp/err" && [ "$(wc -l < "$tmp/csv/study.csv")" -eq 2 ]' \
  "a truncated summary.json: its case left out (rc $rc): $(cat "$tmp/err")"
# a value of 4000 characters (a number): whole in values.tsv and study.csv (it was cut at 511)
long=5.$(printf '0%.0s' $(seq 1 3998))
printf 'study:\n  base: %s\n  name: long\n  vary:\n    - key: tank.radius\n      values: [%s]\n    - key: time.end\n      values: [1.0]\n' \
  "$base" "$long" > "$tmp/long.yaml"
"$study" cases "$tmp/long.yaml" -o "$tmp/long" > /dev/null 2> "$tmp/err"
echo "done 1.5" > "$tmp/long/cases/long/status"
cp "$tmp/csv/cases/case/summary.json" "$tmp/long/cases/long/summary.json"
"$study" collect "$tmp/long" > /dev/null 2>> "$tmp/err"
rc=$?
got=$(python3 -c 'import csv, sys; r = list(csv.DictReader(open(sys.argv[1]))); print(len(r[0]["tank.radius"]), r[0]["time.end"])' "$tmp/long/study.csv" 2>&1)
check '[ $rc -eq 0 ] && [ "$got" = "4000 1.0" ]' "a 4000-character value in study.csv (rc $rc): $got $(cat "$tmp/err")"
# a case name of 254 characters: its scene's comment line overflowed its buffer (valgrind: an invalid write)
printf 'study:\n  base: %s\n  vary:\n    - key: tank.radius\n      values: [5.0]\n      names: [%s]\n    - key: time.end\n      values: [1.0]\n' \
  "$base" "$(printf 'a%.0s' $(seq 1 250))" > "$tmp/longname.yaml"
$vg "$study" cases "$tmp/longname.yaml" -o "$tmp/longname" > /dev/null 2> "$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && [ ! -s "$tmp/err" ] && [ "$(cat "$tmp/longname/cases.list" | wc -c)" -eq 255 ]' "a 254-character case name (rc $rc): $(head -5 "$tmp/err")"
# a study file whose name has a line break: the comment lines naming it stay one line each
cp "$tmp/small.yaml" "$tmp/nl"$'\n'"all: x.yaml"
"$study" cases "$tmp/nl"$'\n'"all: x.yaml" -o "$tmp/nl" > /dev/null 2> "$tmp/err" &&
  "$study" cases "$tmp/nl"$'\n'"all: x.yaml" -o "$tmp/nl" > /dev/null 2>> "$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && ! grep -q "^all: x.yaml" "$tmp/nl/Makefile" "$tmp/nl/cases/0.5/scene.yaml"' \
  "a study named with a line break: no rule or key from its name, a rerun accepted (rc $rc): $(cat "$tmp/err")"
# a record file whose name has a space and a colon: the mesher's rule of the files a case
# reads (OUT/cases/*/mesh.d, included by OUT/Makefile) names it as make reads it; it broke
# the whole Makefile ("multiple target patterns")
cp scenes/records/synthetic-ew.knet "$tmp/x y:z.knet"
printf 'study:\n  base: %s\n  vary:\n    - key: excitation.components[0].file\n      values: ["x y:z.knet"]\n      names: [xyz]\n    - key: roof\n      values: [~]\n' \
  "$base" > "$tmp/colon.yaml"
"$study" cases "$tmp/colon.yaml" -o "$tmp/colon" > /dev/null 2> "$tmp/err"
c=$tmp/colon/cases/xyz_none
"$bin/ukiyane-mesh" "$c/scene.yaml" -o "$c/mesh.h5" --depfile "$c/mesh.d" --quiet > /dev/null 2>> "$tmp/err"
make -n -f "$tmp/colon/Makefile" xyz_none > "$tmp/make" 2>> "$tmp/err"
rc=$?
check '[ $rc -eq 0 ] && ! grep -q "ukiyane-mesh" "$tmp/make"' "make reads the rule of a record named x y:z.knet (rc $rc): $(cat "$tmp/err")"
touch -d "+1 min" "$tmp/x y:z.knet"
make -n -f "$tmp/colon/Makefile" xyz_none > "$tmp/make" 2>> "$tmp/err"
check 'grep -q "ukiyane-mesh" "$tmp/make"' "an edited record remeshes its case: $(cat "$tmp/make" "$tmp/err")"
finish
