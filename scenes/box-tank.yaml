# scenes/box-tank.yaml — a rectangular tank shaken along its length;
# linear theory: omega_n^2 = g (n pi / L) tanh(n pi h / L).
tank:
  shape: box
  length: 1.0              # m, along x
  width: 0.4               # m, along y
  liquid_depth: 0.5        # m
  height: 0.8              # m
mesh:
  size: 0.05               # m
excitation:
  type: sine
  axis: x
  amplitude: 0.05          # m/s^2
  frequency: 0.8           # Hz
time:
  end: 10.0
  step: 0.01
output:
  interval: 0.02
  probes:
    - {name: right, x: 0.5, y: 0.0}
    - {name: left, x: -0.5, y: 0.0}
