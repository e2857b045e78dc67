# The robustness campaign (issue 8): the paper pipeline over the paper's
# worlds (each with its own mission) and three kinds of generated world, with
# sensor noise, a flight controller's attitude error and biases, and wind
# drawn per run. `kestrel campaign` flies every world
# for each seed; docs/campaigns.md shows it sharded over a Slurm job array.
name: robustness
pipeline: ../paper_pipeline.yaml     # what the generated worlds fly
seeds: 100
max_time: 300
randomise:
  wind_speed: [0.0, 2.0]              # mean wind, m/s, in a random horizontal direction
  hardware:                           # sim plugin parameters, uniform in [low, high]
    wind_gust_sigma: [0.0, 0.8]
    lidar_range_noise: [0.01, 0.03]   # default 0.015
    lidar_dropout: [0.0, 0.1]
    imu_accel_noise: [0.01, 0.04]     # default 0.02
    # A flight controller's fused attitude (issue 29): off by 1-2 deg, the
    # error correlated over 0.5-5 s; the estimator is told only its 1-sigma.
    imu_attitude_noise: [0.0175, 0.035]  # rad; default 0.0035
    imu_attitude_tau: [0.5, 5.0]      # s; default 0.5
    imu_accel_bias: [0.03, 0.15]      # m/s^2 per axis at power-on (1-sigma); default 0.03
    imu_gyro_bias: [0.002, 0.01]      # rad/s per axis at power-on (1-sigma); default 0.002
worlds:
  - {name: indoor_gate, mission: ../indoor_gate.yaml}
  - {name: outdoor_passage, mission: ../outdoor_passage.yaml}
  - {name: control_test, mission: ../control_test.yaml}
  - {name: cluttered_hall, generate: cluttered_hall, size: [30, 20, 8], density: 0.5}
  - {name: pillar_forest, generate: pillar_forest, size: [30, 20, 8], density: 0.4}
  - {name: rooms, generate: rooms, size: [24, 16, 4], density: 0.5}
