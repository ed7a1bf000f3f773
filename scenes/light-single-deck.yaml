# scenes/light-single-deck.yaml — the hard case for the coupling (issue 6, case b):
# a light single-deck roof whose deck areal mass is about 2 % of the liquid's
# added mass in the first sloshing mode, rho / (k tanh kh) = 285 kg/m^2 for
# this tank (k = 1.8412 / R).  The seed's staggered loop (coupling: explicit)
# diverges here whatever the step; the default implicit coupling is stable
# (docs/coupling.md, docs/coupling-results.md).
#   deck: one layer of r = 0.025 m particles of 250 kg/m^3
#         -> 250 * (4/3 pi r^3) / (2r)^2 = 6.5 kg/m^2 (2.3 % of 285 kg/m^2)
#   pontoon: 2 layers, 0.075 m wide ring
# The springs are soft (E = 5e6 Pa, solid layers) so that a 20 s run stays
# cheap; the stiffness does not enter the added-mass stability.
tank:
  shape: cylinder
  radius: 0.5              # m
  liquid_depth: 0.5        # m
  height: 1.0              # m
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 0.1                # m
excitation:
  type: sine
  axis: x
  amplitude: 0.050522      # m/s^2 (0.00515 g, the seed's)
  frequency: 0.93          # Hz, near the first coupled mode (docs/coupling-results.md)
free_surface: linear
coupling: implicit
time:
  end: 20.0                # s
  step: 0.01               # s, liquid step (the roof sub-cycles inside it)
output:
  interval: 0.05           # s
  probes:
    - {name: right, x: 0.49, y: 0.0}
    - {name: left, x: -0.49, y: 0.0}
roof:
  type: single-deck
  particle_radius: 0.025   # m
  density: 250.0           # kg/m^3
  layers: 2                # pontoon layers
  pontoon_width: 0.075     # m
  lattice: square
  rim_gap: 0.02            # m
  material: {young: 5.0e6, poisson: 0.3}
  track:
    - {name: right_end, x: 0.45, y: 0.0}
    - {name: center, x: 0.0, y: 0.0}
