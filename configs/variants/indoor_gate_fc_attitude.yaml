# The indoor_gate mission under a flight controller's attitude (issue 29): the
# fused attitude off by 2 deg (1-sigma, correlated over 0.5 s, reported as its
# accuracy), power-on biases at a flight controller's level. The paper
# pipeline's error-state EKF takes that attitude as a tilt measurement only;
# configs/variants/indoor_gate_ekf.yaml flies the paper's EKF for comparison.
include: ../indoor_gate.yaml
hardware:
  params:
    imu_attitude_noise: 0.035
    imu_accel_bias: 0.1
    imu_gyro_bias: 0.005
