# The simulator as hard as a real vehicle (issue 23, item 6), the paper
# pipeline's default (configs/paper_pipeline.yaml includes it): an Ouster
# OS0-128's artefacts under a DJI M210, a flight controller's attitude
# filter with the frame's vibration, power-on biases, and the pipeline's
# answers to them: the map's self filter for the airframe's returns, the
# mixed-pixel filter, and the isolated-return filter (DROR) for smoke and
# dust in the map and in the odometry's input. configs/profiles/ideal.yaml
# undoes all of it (docs/simulator.md says what each artefact costs).
hardware:
  params:
    lidar_airframe: m210
    lidar_airframe_returns: true
    lidar_range_noise_per_m: 0.0005
    lidar_beam_divergence: 0.0061
    lidar_mixed_pixel_prob: 0.5
    lidar_detection_range: 55
    lidar_calibration_error: 0.0005
    lidar_extrinsic_error_m: 0.01
    lidar_extrinsic_error_rad: 0.005
    lidar_stamp_jitter: 0.002
    lidar_packet_loss: 0.001
    lidar_sweep_loss: 0.002
    imu_attitude_source: filter
    imu_attitude_noise: 0.035      # what the flight controller reports of its attitude
    imu_vibration_accel: 0.5
    imu_vibration_gyro: 0.02
    imu_accel_bias: 0.1
    imu_gyro_bias: 0.005
odometry:
  params:
    isolated_neighbours: 3         # smoke's and dust's early returns do not reach MARS's surfels (DROR's k_min)
    self_filter_min: [-0.46, -0.46, -0.45]  # the M210's props (0.42 m out) and legs (0.4 m down) stay out of MARS:
    self_filter_max: [0.46, 0.46, 0.15]     # they move with the sensor and pin the pose to "not moved"
    extent_weight: 0.0             # plane-to-plane surfel pairs: where the beams fell in a cell is no information (docs/simulator.md, tunnel)
    drop_weak_terms: true          # along an axis the last sweep left unlocalizable only the pairs that constrain it count (X-ICP), lines by their narrowest direction
    degenerate_prior: true         # and there the estimator's position (IMU-carried) replaces the constant-velocity prediction (tunnel_probe 8/10 against 6/10)
mapping:
  params:
    self_filter_radius: 0.7        # the M210's props and legs stay out of the map
scan_filter:
  mixed_pixel_angle: 10            # deg: the OS0's mixed pixels at depth edges stay out of the map
  isolated_neighbours: 3           # nor do smoke's early returns (DROR's k_min)
