# The IMU sends NaN for 0.5 s. Expected: the samples are rejected, the IMU
# watchdog trips -> land at once (no attitude is worse than no position).
include: base.yaml
name: fault_imu_nan
faults:
  - {type: imu_nan, at: 12.0, duration: 0.5}
