# The flight controller's clock jumps 2 s back 12 s into the flight: every
# IMU sample from then on is stamped 2 s before it was taken. Expected: the
# newest sample is 2 s old at once, the IMU watchdog trips -> land at once
# (the estimator refuses the samples as older than its history) -> disarm
# on the ground.
include: base.yaml
name: fault_clock_jump_back
faults:
  - {type: clock_jump, at: 12.0, offset: -2.0}
