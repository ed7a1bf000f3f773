# studies/tank-farm.yaml — a tank farm's site assessment in miniature:
# 3 tanks x 2 records x 2 roofs = 12 cases (docs/studies.md).
#   ukiyane-study run studies/tank-farm.yaml -o out/tank-farm -j 2
# Coarse meshes: each case runs in seconds (the roofed ones longest).
study:
  base: tank-farm-base.yaml
  name: "{tank}_{record}_{roof}"
  vary:
    # the tanks: every size scales with the radius (mesh, roof particles, gaps)
    - axis: tank
      zip:
        tank.radius:           [3.0, 5.0, 8.0]
        tank.liquid_depth:     [2.5, 4.0, 6.0]
        tank.height:           [4.0, 6.0, 9.0]
        mesh.size:             [0.6, 1.0, 1.6]
        mesh.surface_size:     [0.45, 0.7, 1.1]
        mesh.gap_size:         [0.15, 0.25, 0.4]
        roof.particle_radius:  [0.15, 0.25, 0.4]
        roof.pontoon_width:    [0.6, 1.0, 1.6]
        roof.rim_gap:          [0.15, 0.25, 0.4]
      names: [r3, r5, r8]
    # the records: a K-NET and a PEER component, both along x
    - axis: record
      key: excitation.components[0]
      values:
        - {axis: x, file: ../scenes/records/synthetic-ew.knet, format: knet}
        - {axis: x, file: ../scenes/records/synthetic-ns.at2, format: peer}
      names: [knet-ew, peer-ns]
    # the roofs: none, or the base scene's single deck (the linear roof model)
    - axis: roof
      key: roof
      values:
        - ~
        - {type: single-deck, model: linear, particle_radius: 0.25, density: 1500.0, layers: 3,
           pontoon_width: 1.0, rim_gap: 0.25, material: {young: 2.0e9, poisson: 0.3, thickness: 0.01}}
      names: [none, single-deck]
  # for --backend slurm (per array task)
  slurm: {time: "00:10:00", mem: 1G, cpus_per_task: 1}
