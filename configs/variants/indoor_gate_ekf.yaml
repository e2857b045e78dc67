# The indoor_gate mission with the paper's EKF (3.E, in the manner of
# robot_localization) in place of the error-state EKF, for an A/B comparison:
# it takes the flight controller's attitude as the truth, so it is as good as
# that attitude (compare both under imu_attitude_noise: 0.035, issue 29).
include: ../indoor_gate.yaml
estimation:
  plugin: ekf
