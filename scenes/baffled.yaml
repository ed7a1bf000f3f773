# scenes/baffled.yaml — geometries/baffled.geo (R = 0.5 m, depth 0.6 m, solid
# annular baffle 0.35..0.5 m at z = -0.2) shaken along x.
tank:
  shape: geo
  geo: ../geometries/baffled.geo   # relative to this file
  liquid_depth: 0.6        # m (docs/geometries.md)
  height: 1.0              # m
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 0.06               # m
excitation:
  type: sine
  axis: x
  amplitude: 0.050522      # m/s^2 (0.00515 g, as scenes/seed-validation.yaml)
  frequency: 0.875         # Hz
free_surface: linear
time:
  end: 10.0                # s
  step: 0.01               # s
output:
  interval: 0.02           # s
  probes:                  # at the wall
    - {name: right, x: 0.5, y: 0.0}
    - {name: left, x: -0.5, y: 0.0}
