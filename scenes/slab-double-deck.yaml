# scenes/slab-double-deck.yaml — a 2D cross-section of a double-deck floating
# roof as a slab: bottom and top one-layer decks joined by 3-layer rim columns
# at both ends, a rim gap at each end, no seal; rung in its first sloshing mode
# by a two-cycle burst along x.
#
# Footprint and pontoon as in scenes/slab-single-deck.yaml (4 diameters wide,
# 3 rows of particles, one pontoon column at each end of each row).  The top
# deck rests only on the end columns: it spans 0.92 m, so the roof is stiff
# (E = 5e6 Pa) to carry it: it sags 5 mm at rest (with 5e5 Pa it sags onto the
# bottom deck).
#   roof: 156 particles (2 decks x 3 x 25, columns' middle layer 6) of
#         r = 0.02 m, 250 kg/m^3: 1.307 kg on the 1.00 x 0.17 m footprint,
#         m_s = 7.688 kg/m^2, draft 7.69 mm
#   mass ratio m_s / (rho / (k tanh kh)) = 7.688 / 365.0 = 0.0211 (k = pi/L)
#   no seal: the roof sways +-4.5 mm in its 20 mm gap and touches no wall in 20 s
# First frequency (probe `under`, 3-10 s, scripts/first-frequency.py): 0.8270 Hz.
# Limp uniform-roof theory (uk_theory_roof_frequency with m_s): 0.8153 Hz; the
# roof is 1.4 % stiffer: the mass spread over the tank width explains 0.18 %
# (0.8168 Hz), the rim mass at the ends -0.03 % (0.8166 Hz), the decks' bending
# +0.37 % (0.8196 Hz) (the section-9 Galerkin extended to a mass and a bending
# stiffness varying along x).  The last +0.9 % is beyond that theory: the
# unsealed roof's sway, the rim columns' tilt, the top deck hanging on them (a
# sealed copy gives 0.8266 Hz).  Bare tank 0.8251 Hz.
tank:
  shape: box
  length: 1.04             # m, along x (L/2 - gap = 25 r)
  width: 0.21              # m: footprint 0.17 m + 2 gaps
  liquid_depth: 0.5        # m
  height: 0.8              # m
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 0.05               # m; no gap_size (gap_size 0.03 gives +0.03 % at 1.8 x the cost)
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
    - {name: under, x: 0.416, y: 0.0}      # 0.4 L, under the roof near its end
    - {name: gap_right, x: 0.51, y: 0.0}
    - {name: gap_left, x: -0.51, y: 0.0}
roof:
  type: double-deck
  particle_radius: 0.02    # m
  density: 250.0           # kg/m^3
  layers: 3                # bottom deck, rim, top deck
  pontoon_width: 0.04      # m: one particle column at each end
  lattice: square
  rim_gap: 0.02            # m, 1.9 % of L at each end
  material: {young: 5.0e6, poisson: 0.3}
  time_step: 4.8e-5        # s, 0.89 of the stability limit 5.38e-5 s (the default, half
                           # of it, costs 1.7 x as much; the first frequency is the same to 1e-5 Hz)
  track:
    - {name: right_end, x: 0.48, y: 0.0}   # the rim column's top particle
    - {name: center, x: 0.0, y: 0.0}
