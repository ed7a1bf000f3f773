# scenes/slab-plate.yaml — a 2D cross-section of a floating-roof tank (the
# source thesis's view) as a slab: a box tank three particle diameters of roof
# wide, a one-layer limp plate roof, a rim gap at each end, rung in its first
# sloshing mode by a two-cycle burst along x.
#
# The roof footprint is the box less roof.rim_gap on all four sides
# (docs/packing.md), so the tank is W = 2r n + 2 gap wide (n = 3 rows of
# particles) and a free strip of the gap width runs along each long wall too.
#   roof: 75 particles (3 rows x 25) of r = 0.02 m, 250 kg/m^3: 0.6283 kg on
#         the 1.00 x 0.12 m footprint, m_s = 5.236 kg/m^2, draft 5.24 mm
#   mass ratio m_s / (rho / (k tanh kh)) = 5.236 / 365.0 = 0.0143 (k = pi/L)
#   E = 1e4 Pa, material.thickness 0.01 m: D k^4 / (rho g) < 1e-6, limp
#   seal: without it the roof sways +-5 mm in its 20 mm gap and the first
#         frequency rises by 0.45 %; with it the sway is below 0.4 mm
# First frequency (probe `under`, 3-10 s, Hann-windowed spectral peak,
# scripts/first-frequency.py): 0.8198 Hz.  Limp-roof theory
# (uk_theory_roof_frequency, box, L, h - draft, gap, m_s; docs/coupling.md
# section 9): 0.8184 Hz (+0.17 %); with the roof's mass spread over the whole
# tank width (m_s x 0.12 / 0.16 = 3.93 kg/m^2, what the 2D theory means by
# m_s here) 0.8198 Hz (+0.004 %).  Bare tank 0.8251 Hz.
tank:
  shape: box
  length: 1.04             # m, along x: L/2 - gap = 0.50 m = 25 r, the roof's end
                           # particles reach the footprint edge
  width: 0.16              # m: 3 rows of 2r plus the 0.02 m gap on each side
  liquid_depth: 0.5        # m
  height: 0.8              # m
liquid:
  density: 1000.0          # kg/m^3
  damping: 0.0             # 1/s
mesh:
  size: 0.05               # m (at most width/2)
  gap_size: 0.03           # m; 0.02 gives the same first frequency to 0.005 %
excitation:
  type: table              # two-cycle Hann-windowed sine burst, 0.05 m/s^2 at 0.82 Hz
  axis: x                  # (scripts/burst.py; the path is relative to this file)
  file: records/burst-0.82hz.csv
free_surface: linear
time:
  end: 10.0                # s
  step: 0.01               # s, liquid step (the roof sub-cycles inside it)
output:
  interval: 0.02           # s
  probes:
    - {name: under, x: 0.416, y: 0.0}      # 0.4 L, under the roof near its end
    - {name: gap_right, x: 0.51, y: 0.0}   # in the rim gaps
    - {name: gap_left, x: -0.51, y: 0.0}
roof:
  type: plate
  particle_radius: 0.02    # m
  density: 250.0           # kg/m^3
  layers: 1
  lattice: square
  rim_gap: 0.02            # m, 1.9 % of L at each end
  material: {young: 1.0e4, poisson: 0.3, thickness: 0.01}
  seal: {stiffness: 1.0e4, damping: 0.0, friction: 0.0}
  track:
    - {name: right_end, x: 0.48, y: 0.0}
    - {name: center, x: 0.0, y: 0.0}
