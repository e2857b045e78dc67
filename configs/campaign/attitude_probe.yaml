# The robustness campaign's randomisation over the three paper missions only:
# the probe of issue 29 (a flight controller's 1-2 deg attitude error and its
# biases), small enough for the test suite at 5 seeds (tests/missions).
name: attitude_probe
pipeline: ../paper_pipeline.yaml
seeds: 5
max_time: 300
randomise:
  wind_speed: [0.0, 2.0]
  hardware:
    wind_gust_sigma: [0.0, 0.8]
    lidar_range_noise: [0.01, 0.03]
    lidar_dropout: [0.0, 0.1]
    imu_accel_noise: [0.01, 0.04]
    imu_attitude_noise: [0.0175, 0.035]
    imu_attitude_tau: [0.5, 5.0]
    imu_accel_bias: [0.03, 0.15]
    imu_gyro_bias: [0.002, 0.01]
worlds:
  - {name: indoor_gate, mission: ../indoor_gate.yaml}
  - {name: outdoor_passage, mission: ../outdoor_passage.yaml}
  - {name: control_test, mission: ../control_test.yaml}
