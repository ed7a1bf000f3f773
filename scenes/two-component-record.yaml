# scenes/two-component-record.yaml — a roofless cylinder under two recorded
# horizontal components: x from a K-NET file, y from a PEER file (both
# synthetic, written by scripts/records.py; docs/formats.md, "Earthquake
# records").  Coarse on purpose: it meshes and runs in well under a minute.
# The first sloshing period of this tank (R 5 m, 4 m deep) is 3.5 s, inside
# the records' 3.5-12 s surface-wave band.
tank:
  shape: cylinder
  radius: 5.0              # m
  liquid_depth: 4.0        # m
  height: 6.0              # m
mesh:
  size: 1.0                # m
  surface_size: 0.7        # m
excitation:
  type: record
  components:
    - {axis: x, file: records/synthetic-ew.knet, format: knet}            # gal counts; baseline mean (the K-NET default)
    - {axis: y, file: records/synthetic-ns.at2, format: peer, scale: 1.0} # g; baseline none
free_surface: linear
time:
  end: 60.0                # s, the records' length
  step: 0.05               # s
output:
  interval: 0.2            # s
  probes:
    - {name: east, x: 5.0, y: 0.0}
    - {name: north, x: 0.0, y: 5.0}
