# scenes/full-scale-single-deck.yaml — a full-size floating-roof tank of the
# Tomakomai class (the tanks that sloshed and burned in the 2003 Tokachi-oki
# earthquake) under a synthetic long-period record: a single-deck roof (3-layer
# annular pontoon, one-layer steel deck) in a 42.7 m tank.
#   tank: R = 21.35 m, liquid 18 m deep, wall 24 m: first sloshing mode
#         k1 = 1.8412 / R = 0.08624 1/m, T1 = 2 pi / sqrt(g k1 tanh(k1 H))
#         = 7.144 s (f1 = 0.1400 Hz); crude oil-like liquid, 700 kg/m^3
#   record: scenes/records/long-period-150s.csv (scripts/long-period.py:
#         synthetic, PGA 0.65 m/s^2, body waves first, a 3.5-12 s surface-wave
#         train at 40-80 s, pSv(7.14 s, 0.5 %) = 0.81 m/s)
#   roof: r = 0.25 m particles of 134 kg/m^3: a particle's mass over its
#         (2r)^2 cell is 134 (4/3 pi r^3) / (2r)^2 = 35.1 kg/m^2, the mass of
#         a 4.5 mm steel deck plate (7850 x 0.0045 = 35.3 kg/m^2); the
#         pontoon, 3 layers over 3.5 m, 105 kg/m^2; the deck stands for a
#         4.5 mm steel plate (material.thickness), the pontoon's layers are
#         solid (docs/theory.md, calibration)
#   rim gap 0.25 m (one particle radius), a rim seal: K = 1e4 N/m^2 per metre
#         of rim (an assumed order for a foam or shoe seal: 1 kN per metre of
#         rim at 0.1 m compression); its sway period 2 pi sqrt(m / (K pi R_roof))
#         is about 2 s, well below T1.  No seal friction: with it (e.g. 0.3)
#         roof.model auto picks the EDEM, whose 2.0e-6 s step (below) takes days
#   mesh: 2.0 m on wall and bottom, 1.2 m on the free surface (about 60
#         elements along the first mode's wavelength 2 pi / k1 = 73 m), 0.25 m
#         in the rim gap and next to it (mesh.gap_size = the gap's width): one
#         element across the gap, and the roof's vertical edge (its draft,
#         0.077 m, high; one element high) in elements 0.25 m long.  Without
#         gap_size: 2615 nodes, the gap one sliver row across (11.9 deg, wave
#         heights in the gap off, docs/coupling-results.md) and the edge
#         atan(0.077 / 1.2) = 3.7 deg; with it 5987 nodes, smallest angle
#         17.1 deg (the edge, atan(0.077 / 0.25)) (docs/geometries.md)
#   time: 0.05 s liquid step (143 steps per T1; on the roofless twin 0.124 of
#         the RK4 limit, and within 2 mm of a 0.01 s run's wall heights over
#         150 s), 150 s, a record every 0.5 s
#   roof model: auto picks the linear roof (load-dependent Ritz modes up to
#         13.5 Hz, 23 s to find; 3 sub-steps of 0.0167 s per liquid step)
#   EDEM (roof.model: edem): the steel pontoon's stability limit is 2.0e-6 s (a
#         rotation of a pontoon particle): 49 888 roof sub-steps of 1.0e-6 s per
#         liquid step, 1.5e8 in all.  The EDEM alone runs this roof at 2.9e6
#         particle-steps/s (one thread, on the hydrostatic stand-in), 150 s per
#         liquid step: over 5 days for the 150 s, and the settling of the roof
#         on its buoyancy before t = 0 (several seconds of roof time) hours more
# Measured (make full-scale on 2 cores, linear roof): 481 s for mesh, solve
# and post (solve 440 s, its setup 146 s), 2.9 GB; peak wall elevation in
# the gap 1.537 m (left, 99.5 s; right 1.451 m at 74.5 s: out/full-scale/
# wave_heights.csv; the roofless twin 1.366 m).  The linear roof's monitor
# flags the roof's rotation as a whole above roof.rotation_limit (0.05 rad)
# at 64 s (docs/linear-roof.md): the 1.5 m waves tilt the roof by up to
# 0.072 rad (ukiyane-post's summary, pitch), where the linear kinematics put
# its rim R theta^2 / 2 = 5 cm too far out; the bond strains stay small.
tank:
  shape: cylinder
  radius: 21.35            # m (D = 42.7 m)
  liquid_depth: 18.0       # m
  height: 24.0             # m
liquid:
  density: 700.0           # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 2.0                # m, wall and bottom
  surface_size: 1.2        # m, the free surface
  gap_size: 0.25           # m, the rim gap's width
excitation:
  type: table              # synthetic long-period record (scripts/long-period.py;
  axis: x                  # the path is relative to this file)
  file: records/long-period-150s.csv
free_surface: linear
time:
  end: 150.0               # s, the record's length
  step: 0.05               # s, liquid step (the roof sub-cycles inside it)
output:
  interval: 0.5            # s
  probes:                  # at the wall, in the rim gap
    - {name: right, x: 21.35, y: 0.0}
    - {name: left, x: -21.35, y: 0.0}
roof:
  type: single-deck
  particle_radius: 0.25    # m
  density: 134.0           # kg/m^3, equivalent: the deck particle's mass is the 4.5 mm plate's
  layers: 3                # pontoon layers (1.5 m high)
  pontoon_width: 3.5       # m
  lattice: square
  rim_gap: 0.25            # m
  material: {young: 2.06e11, poisson: 0.3, thickness: 0.0045}   # steel; the deck a 4.5 mm plate
  seal: {stiffness: 1.0e4, damping: 0.0, friction: 0.0}   # friction > 0 needs the EDEM
  track:
    - {name: rim, x: 20.85, y: 0.0}        # the pontoon's outermost particle on +x
    - {name: center, x: 0.0, y: 0.0}
