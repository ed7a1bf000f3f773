# scenes/rainwater-single-deck.yaml — a roof-only static load case: a
# single-deck roof (annular pontoon, one-layer deck) under 250 mm of
# rainwater on its deck, floating on the hydrostatic liquid stand-in.
fluid: hydrostatic
tank:
  shape: cylinder
  radius: 0.5
  liquid_depth: 0.5
  height: 1.0
time:
  end: 0.6                 # s, long enough for the damped roof to settle
output:
  interval: 0.02
roof:
  type: single-deck
  particle_radius: 0.025   # m
  density: 1500.0          # kg/m^3, equivalent: a particle's mass stands for the thin
                           # deck plate and the hollow pontoon it represents, not solid steel
  layers: 6                # pontoon layers: 0.3 m of freeboard structure, so the roof
                           # carries the rain (it sinks by 0.25 m; a 3-layer pontoon would go under)
  pontoon_width: 0.1       # m
  mass_damping: 15.0       # 1/s, about 0.7 of critical for the roof's heave (omega^2 = rho g / m_s,
                           # m_s = 92 kg/m^2): settles to the static state within time.end
  lattice: square
  rim_gap: 0.02            # m
  material: {young: 2.06e11, poisson: 0.3, thickness: 0.005}
  loads:
    - {type: uniform, pressure: 2452.0}   # Pa: 0.25 m of water x 9.81 m/s^2 x 1000 kg/m^3
  track:
    - {name: center, x: 0.0, y: 0.0}
    - {name: rim, x: 0.45, y: 0.0}
