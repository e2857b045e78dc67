# The odometry slips: from t = 17 s, as the vehicle flies east at 1 m/s, every
# pose falls behind by 0.3 m/s^2 (half of it times the time since, squared),
# for 12 s, fresh and unflagged (a LiDAR odometry that a tunnel's walls hold
# back a little more with every sweep: tunnel seed 5 of the campaign). Each
# 2 s window of the IMU-response check sees 0.6 m/s of its 1 m/s, each 4 s
# window of the command check 1.2 of its 2 m/s.
# Expected: the slow-slip statistic (supervisor.imu_drift_span, 8 s: four
# windows summed, judged by the biases from before them) sees 2.4 m/s ->
# estimate_unresponsive -> land by the blind descent -> disarm.
include: base.yaml
name: fault_odometry_slip
faults:
  - {type: odometry_slip, at: 17.0, duration: 12.0, deceleration: 0.3}
