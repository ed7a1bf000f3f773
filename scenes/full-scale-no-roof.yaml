# scenes/full-scale-no-roof.yaml — the roofless twin of
# scenes/full-scale-single-deck.yaml: the same Tomakomai-class tank (R = 21.35 m,
# liquid 18 m deep, 700 kg/m^3), mesh and synthetic long-period record, no roof;
# the bare tank's sloshing to set the roof's against.
#   first mode: k1 = 1.8412 / R = 0.08624 1/m, T1 = 2 pi / sqrt(g k1 tanh(k1 H))
#         = 7.144 s (f1 = 0.13998 Hz; 0.9 f1 = 0.12598 Hz)
#   record: scenes/records/long-period-150s.csv (scripts/long-period.py),
#         pSv(7.14 s, 0.5 %) = 0.81 m/s, pseudo-acceleration Sa = 0.71 m/s^2: the
#         first mode's linear wall height 0.837 R Sa / g = 1.29 m (damping 0.5 %;
#         this liquid has none)
#   mesh: 2.0 m on wall and bottom, 1.2 m on the free surface
#   time: 0.05 s step (143 per T1, 0.124 of the RK4 limit; a 0.01 s run gives
#         the wall heights within 2 mm over 150 s), 150 s; a record every 0.25 s
#         (28 per T1, so a crest is read within 0.6 %)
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
excitation:
  type: table              # synthetic long-period record (scripts/long-period.py;
  axis: x                  # the path is relative to this file)
  file: records/long-period-150s.csv
free_surface: linear
time:
  end: 150.0               # s, the record's length
  step: 0.05               # s
output:
  interval: 0.25           # s
  probes:                  # at the wall
    - {name: right, x: 21.35, y: 0.0}
    - {name: left, x: -21.35, y: 0.0}
