# The disaster campaign's tunnel alone (issue 23, item 7: the supervisor's
# answer to degenerate odometry, tested in the corridor world): the paper
# pipeline with its realistic default, a flight controller's 1-2 deg attitude
# error, biases and wind, in a 120 m tunnel drawn per seed. The test suite
# flies 3 seeds (tests/missions/check_tunnel_probe.cmake); docs/faults.md says
# what the supervisor does there.
name: tunnel_probe
pipeline: ../paper_pipeline.yaml
profiles: [../profiles/realistic.yaml]
seeds: 10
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
  - {name: tunnel, generate: tunnel, size: [120, 6, 5], density: 0.8}
