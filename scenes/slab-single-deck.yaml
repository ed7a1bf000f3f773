# scenes/slab-single-deck.yaml — a 2D cross-section of a single-deck floating
# roof as a slab: pontoon columns of 3 layers at both ends, a one-layer deck
# between them, a rim gap at each end; rung in its first sloshing mode by a
# two-cycle burst along x.
#
# The footprint is the box less roof.rim_gap on all sides (docs/packing.md); the
# pontoon ring is every site closer than pontoon_width to the footprint edge, so
# the footprint is 4 diameters wide (hy = 0.085 m) for 3 rows of particles: the
# side rows' centres are 0.045 m from the edge, beyond pontoon_width 0.04, and
# stay deck; only the end column of each row is pontoon.
#   roof: 87 particles (deck 3 x 23, pontoon 2 ends x 3 rows x 3 layers) of
#         r = 0.02 m, 250 kg/m^3: 0.7288 kg on the 1.00 x 0.17 m footprint,
#         m_s = 4.287 kg/m^2, draft 4.29 mm
#   mass ratio m_s / (rho / (k tanh kh)) = 4.287 / 365.0 = 0.0117 (k = pi/L)
#   E = 5e5 Pa, solid layers: deck D = 2.9 N m per metre of roof width,
#         D k^4 / (rho g) = 0.025: a flexible deck
#   seal: without it the roof sways +-5 mm in its 20 mm gap
# First frequency (probe `under`, 3-10 s, scripts/first-frequency.py): 0.8242 Hz.
# Limp uniform-roof theory (uk_theory_roof_frequency with m_s): 0.8196 Hz, so
# the roof is 0.55 % stiffer.  The section-9 Galerkin extended to a mass and a
# bending stiffness varying along x gives, with the mass spread over the tank
# width, 0.8205 Hz, with the pontoon mass at the ends 0.8200 Hz, with
# the deck's bending as well 0.8215 Hz; most of the last +0.33 % is the seal,
# which acts on all three layers of the end columns and so holds their tilt
# (with seal.stiffness 2e3 the frequency is 0.8226 Hz).  Bare tank 0.8251 Hz.
tank:
  shape: box
  length: 1.04             # m, along x (L/2 - gap = 25 r)
  width: 0.21              # m: footprint 0.17 m (3 rows of 2r and 0.025 m each side) + 2 gaps
  liquid_depth: 0.5        # m
  height: 0.8              # m
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 0.05               # m
  gap_size: 0.03           # m
excitation:
  type: table              # two-cycle Hann-windowed sine burst, 0.05 m/s^2 at 0.82 Hz
  axis: x                  # (scripts/burst.py; the path is relative to this file)
  file: records/burst-0.82hz.csv
free_surface: linear
time:
  end: 10.0                # s
  step: 0.01               # s
output:
  interval: 0.02           # s
  probes:
    - {name: under, x: 0.416, y: 0.0}      # 0.4 L, under the deck near the pontoon
    - {name: gap_right, x: 0.51, y: 0.0}
    - {name: gap_left, x: -0.51, y: 0.0}
roof:
  type: single-deck
  particle_radius: 0.02    # m
  density: 250.0           # kg/m^3
  layers: 3                # pontoon layers
  pontoon_width: 0.04      # m: one particle column at each end
  lattice: square
  rim_gap: 0.02            # m, 1.9 % of L at each end
  material: {young: 5.0e5, poisson: 0.3}
  seal: {stiffness: 1.0e4, damping: 0.0, friction: 0.0}
  track:
    - {name: right_end, x: 0.48, y: 0.0}   # the pontoon's top particle
    - {name: center, x: 0.0, y: 0.0}
