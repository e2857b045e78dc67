# The odometry sticks: from t = 17 s, as the vehicle flies east at 1 m/s,
# every pose is the one it gave then, for 10 s, fresh and unflagged (a LiDAR
# odometry held by a featureless tunnel). The estimate slows to a stop where
# the vehicle is not, and the controller, seeing it on its plan, commands
# little: the command check (command_response_limit) stays under its limit.
# Expected: the IMU-response check (imu_response_limit) sees that the vehicle
# never braked -> estimate_unresponsive -> land by the blind descent, braking
# from the IMU's velocity -> disarm. Without it the vehicle flew on 12.6 m
# until the odometry came back as a 13 m jump.
include: base.yaml
name: fault_odometry_stuck
faults:
  - {type: odometry_stuck, at: 17.0, duration: 10.0}
