# studies/tank-farm-base.yaml — the base scene of studies/tank-farm.yaml: a
# cylinder with a steel-like single-deck roof (the linear roof model) under one
# recorded horizontal component.  The study varies the tank, the record and the
# roof; coarse meshes and 20 s of record keep a case to seconds.
tank:
  shape: cylinder
  radius: 5.0              # m
  liquid_depth: 4.0        # m
  height: 6.0              # m
mesh:
  size: 1.0                # m
  surface_size: 0.7        # m
  gap_size: 0.25           # m, one element across the rim gap (no slivers)
excitation:
  type: record
  components:
    - {axis: x, file: ../scenes/records/synthetic-ew.knet, format: knet}
free_surface: linear
time:
  end: 20.0                # s
  step: 0.05               # s
output:
  interval: 0.2            # s
roof:
  type: single-deck
  model: linear
  particle_radius: 0.25    # m
  density: 1500.0          # kg/m^3
  layers: 3
  pontoon_width: 1.0       # m
  rim_gap: 0.25            # m
  material: {young: 2.0e9, poisson: 0.3, thickness: 0.01}
