# The odometry diverges: every pose from t = 12 s on is 2 m off. Expected: the
# jump is detected and rejected -> hold; since every later pose is as far off,
# the odometry stays stale -> land, on IMU prediction.
include: base.yaml
name: fault_odometry_jump
faults:
  - {type: odometry_jump, at: 12.0, offset: [0.0, 2.0, 0.0]}
