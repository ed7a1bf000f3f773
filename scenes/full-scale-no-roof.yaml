# scenes/full-scale-no-roof.yaml — the roofless twin of
# scenes/full-scale-single-deck.yaml: the same Tomakomai-class tank (R = 21.35 m,
# liquid 18 m deep, 700 kg/m^3), mesh and synthetic long-period record, no roof;
# the bare tank's sloshing to set the roof's against.
#   first mode: k1 = 1.8412 / R = 0.08624 1/m, T1 = 2 pi / sqrt(g k1 tanh(k1 H))
#         = 7.1447 s (f1 = 0.139964 Hz; 0.9 f1 = 0.125967 Hz)
#   record: scenes/records/long-period-150s.csv (scripts/long-period.py):
#         at T1 undamped, Sa = 0.7545 m/s^2 (0.5 %: pSv 0.81 m/s, Sa 0.709 m/s^2);
#         the first mode alone at the wall: 2 / (1.8412^2 - 1) R Sa / g
#         = 0.8368 R Sa / g = 1.374 m (this liquid has no damping)
#   mesh: 2.0 m on wall and bottom, 1.2 m on the free surface
#   time: 0.05 s step (143 per T1, 0.124 of the RK4 limit; a 0.01 s run gives
#         the wall heights within 2 mm over 150 s), 150 s; a record every 0.25 s
#         (28 per T1, so a crest is read within 0.6 %)
# Measured (mesh, solve, post; 2469 nodes; solve 9.1 s wall, 280 MB, one
# thread): peak wall elevation 1.366 m (probe right, a trough at 71.25 s; left
# 1.364 m), 0.6 % below the first mode alone above; first frequency
# 0.1399704 Hz (free sloshing over 150-450 s of this scene run to time.end 450,
# scripts/first-frequency.py --t0 150 --fmin 0.1 --fmax 0.2, which prints 5
# decimals): theory 0.1399638 Hz, +0.005 %.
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
