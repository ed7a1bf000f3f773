# scenes/seed-validation.yaml — the source thesis's linear-theory check
tank:
  shape: cylinder          # cylinder | box | geo
  radius: 0.5              # m (cylinder); box uses length (x) and width (y)
  liquid_depth: 0.6        # m, still liquid depth
  height: 1.0              # m, wall height
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # mu in 1/s (the seed's linear damping term)
mesh:
  size: 0.06               # m, target triangle edge
  surface_size: 0.03       # m, finer on the free surface (docs/accuracy.md: the surface
                           # sets the sloshing frequency error)
excitation:
  type: sine               # none | sine | table
  axis: x
  amplitude: 0.050522      # m/s^2 (0.00515 g)
  frequency: 0.875         # Hz
free_surface: linear       # linear | nonlinear
time:
  end: 10.0                # s
  step: 0.01               # s, liquid time step
output:
  interval: 0.02           # s
  probes:                  # surface elevation sampled at these (x, y)
    - {name: right, x: 0.5, y: 0.0}
    - {name: left, x: -0.5, y: 0.0}
