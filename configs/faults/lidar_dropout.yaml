# The LiDAR delivers nothing for 2 s in mid-flight. Expected: the odometry
# watchdog trips -> hold (the EKF predicts on the IMU); the sweeps return ->
# nominal; the mission goes on and ends on the ground.
include: base.yaml
name: fault_lidar_dropout
faults:
  - {type: lidar_dropout, at: 12.0, duration: 2.0}
