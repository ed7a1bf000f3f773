# scenes/seed-floating-roof.yaml — the source thesis's floating-roof scene:
# cylinder W = 1 m, liquid depth 0.5 m, a solid 3-layer particle roof.
# The thesis does not give this scene's excitation; the validation case's
# sine (0.00515 g at 0.875 Hz along x) is used.
tank:
  shape: cylinder
  radius: 0.5              # m (W = 1 m)
  liquid_depth: 0.5        # m
  height: 1.0              # m
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 0.1                # m, a coarse mesh of the thesis's order (376 elements)
excitation:
  type: sine
  axis: x
  amplitude: 0.050522      # m/s^2 (0.00515 g)
  frequency: 0.875         # Hz
free_surface: linear
time:
  end: 1.5                 # s
  step: 0.01               # s, liquid time step (the roof sub-cycles inside it)
output:
  interval: 0.05           # s
  probes:
    - {name: right, x: 0.5, y: 0.0}
    - {name: left, x: -0.5, y: 0.0}
roof:
  type: plate              # plate | single-deck | double-deck
  particle_radius: 0.02    # m
  density: 950.0           # kg/m^3
  layers: 3
  lattice: square          # square | hex
  rim_gap: 0.01            # m, roof edge to wall
  # The thesis gives no stiffness for this roof.  Its step of 1e-5 s is stable
  # only for E up to about 3.8e8 Pa (docs/theory.md, time step), so its roof was
  # soft; 5e7 Pa (a soft polymer plate) keeps the 1.5 s run within minutes.
  material: {young: 5.0e7, poisson: 0.3}
  track:
    - {name: right_end, x: 0.47, y: 0.0}
    - {name: center, x: 0.0, y: 0.0}
