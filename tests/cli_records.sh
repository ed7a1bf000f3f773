#!/usr/bin/env bash
# Earthquake records end to end: scripts/records.py rewrites the shipped
# example records byte for byte; scenes/two-component-record.yaml meshes, its
# case file holds the processed samples (the solve runs with the record files
# gone), the plan states each component, post plots excitation.png; a bad
# record fails the mesher with one line (scene key, then file:line) and no
# case file.
source "$(dirname "$0")/support/cli.sh"

mkdir -p "$tmp/gen" "$tmp/s/records"
python3 scripts/records.py -d "$tmp/gen"
for f in synthetic-ew.knet synthetic-ns.at2; do
  check "cmp -s '$tmp/gen/$f' 'scenes/records/$f'" "scripts/records.py does not rewrite scenes/records/$f"
done

cp scenes/two-component-record.yaml "$tmp/s/"
cp scenes/records/synthetic-ew.knet scenes/records/synthetic-ns.at2 "$tmp/s/records/"
check "'$bin/ukiyane-mesh' '$tmp/s/two-component-record.yaml' -o '$tmp/mesh.h5' -q --depfile '$tmp/mesh.d'" "mesh failed"
check "grep -q 'records/synthetic-ew.knet' '$tmp/mesh.d' && grep -q 'records/synthetic-ns.at2' '$tmp/mesh.d'" \
  "the depfile does not list the record files"
mv "$tmp/s/records" "$tmp/s/gone"
check "'$bin/ukiyane-solve' run '$tmp/mesh.h5' -o '$tmp/results.h5' > '$tmp/plan' 2> '$tmp/err'" \
  "solve without the record files failed: $(cat "$tmp/err" 2>/dev/null)"
check "grep -q 'x: .*synthetic-ew.knet (knet, 6001 samples, dt 0.01 s, units gal, scale 1, delay 0 s, baseline mean)' '$tmp/plan'" \
  "the plan does not state the K-NET component: $(cat "$tmp/plan")"
check "grep -q 'y: .*synthetic-ns.at2 (peer, 3001 samples, dt 0.02 s, units g, scale 1, delay 0 s, baseline none)' '$tmp/plan'" \
  "the plan does not state the PEER component"
check "'$bin/ukiyane-post' '$tmp/results.h5' --out '$tmp/post' -q && [ -s '$tmp/post/excitation.png' ]" \
  "post wrote no excitation.png"
mv "$tmp/s/gone" "$tmp/s/records"

# bad records: one line naming the scene key and the record's file:line; no case file
expect_error() { # expected-substring
  rm -f "$tmp/bad.h5"
  mesh_fails "$tmp/s/two-component-record.yaml" "$tmp/bad.h5" "$1"
}
cp "$tmp/s/records/synthetic-ew.knet" "$tmp/knet"
sed -i '30s/^\( *[-0-9]*\) /\1.5 /' "$tmp/s/records/synthetic-ew.knet"
expect_error "excitation.components[0].file: $tmp/s/records/synthetic-ew.knet:30: expected an integer count"
cp "$tmp/knet" "$tmp/s/records/synthetic-ew.knet"
sed -i '4s/3001/3002/' "$tmp/s/records/synthetic-ns.at2"
expect_error "synthetic-ns.at2:605: 3001 values, expected NPTS = 3002"
sed -i 's/format: peer, scale: 1.0/format: peer, units: g/' "$tmp/s/two-component-record.yaml"
expect_error "excitation.components[1].units: only used with format table"

finish
