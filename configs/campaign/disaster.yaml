# The disaster-site campaign (issue 23, item 8): the paper pipeline with the
# realistic simulator profile over the four worlds of meshes (a collapsed
# building, a wooded yard on rough ground, a long tunnel, a smoke-filled
# hall), each drawn anew per seed, and over the paper's own three missions.
# The noise, the flight controller's attitude error and the wind are drawn
# per run as in robustness.yaml. docs/campaigns.md has the table.
name: disaster
pipeline: ../paper_pipeline.yaml
profiles: [../profiles/realistic.yaml]
seeds: 100
max_time: 400
randomise:
  wind_speed: [0.0, 2.0]
  hardware:
    wind_gust_sigma: [0.0, 0.8]
    imu_attitude_noise: [0.0175, 0.035]
    imu_attitude_tau: [0.5, 5.0]
    imu_accel_bias: [0.03, 0.15]
    imu_gyro_bias: [0.002, 0.01]
worlds:
  - {name: rubble, generate: rubble, size: [30, 20, 8], density: 0.5}
  - {name: forest_yard, generate: forest_yard, size: [40, 30, 8], density: 0.5}
  - {name: tunnel, generate: tunnel, size: [120, 6, 5], density: 0.8}
  - {name: smoke_hall, generate: smoke_hall, size: [30, 20, 8], density: 0.5}
  - {name: indoor_gate, mission: ../indoor_gate.yaml}
  - {name: outdoor_passage, mission: ../outdoor_passage.yaml}
  - {name: control_test, mission: ../control_test.yaml}
