# The simulator without its real-world artefacts (issue 23, item 6): the
# sensors as they were before it, for the tests that need exact sensors and
# for A/B runs against the realistic default. Every key the realistic profile
# sets is put back to the sim plugin's default (an OS0-128 with 1.5 cm range
# noise and 2 % dropout, nothing more; a fused attitude 0.2 deg off) and the
# map's and the odometry's filters for those artefacts are off. Include it
# after a mission: `include: [../indoor_gate.yaml, ../profiles/ideal.yaml]`
# (configs/variants/indoor_gate_ideal.yaml), or in a campaign's `profiles:`.
hardware:
  params:
    lidar_airframe: body
    lidar_airframe_returns: false
    lidar_range_noise_per_m: 0
    lidar_beam_divergence: 0
    lidar_mixed_pixel_prob: 0
    lidar_detection_range: 0
    lidar_calibration_error: 0
    lidar_extrinsic_error_m: 0
    lidar_extrinsic_error_rad: 0
    lidar_stamp_jitter: 0
    lidar_packet_loss: 0
    lidar_sweep_loss: 0
    imu_attitude_source: noise
    imu_attitude_noise: 0.0034906585  # 0.2 deg
    imu_vibration_accel: 0
    imu_vibration_gyro: 0
    imu_accel_bias: 0.03
    imu_gyro_bias: 0.002
odometry:
  params:
    isolated_neighbours: 0
    self_filter_min: [-0.25, -0.2, -0.05]
    self_filter_max: [0.25, 0.2, 0.12]
    extent_weight: 1.0
    drop_weak_terms: false
    degenerate_prior: false
mapping:
  params:
    self_filter_radius: 0
scan_filter:
  mixed_pixel_angle: 0
  isolated_neighbours: 0
