# The odometry slot on the paper's missions (issue 27): MARS against the
# GICP baseline on the same flights. Each flight is the mission file's
# pipeline with the odometry section replaced by the variant's; at a seed both
# variants meet the same world, sensor noise and wind. Figures per flight:
# ATE, compute time per scan, refused estimates, success, collisions.
# Both are charged the paper pipeline's 50 ms per sweep (timing.charge: fixed),
# so the flights compare accuracy; the measured time per scan is a figure.
name: odometry_mars_gicp
slot: odometry
seeds: [1, 2, 3]
variants:
  mars:
    plugin: mars
    latency: 0.05
    params:            # the realistic profile's (configs/profiles/realistic.yaml): the section is replaced whole
      isolated_neighbours: 3
      self_filter_min: [-0.46, -0.46, -0.45]
      self_filter_max: [0.46, 0.46, 0.15]
      extent_weight: 0.0
  gicp:
    plugin: gicp
    latency: 0.05
missions: [../control_test.yaml, ../indoor_gate.yaml, ../outdoor_passage.yaml]
