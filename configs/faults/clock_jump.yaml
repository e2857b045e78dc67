# The flight controller's clock jumps 2 s ahead 12 s into the flight (a
# time-sync step, issue 24): every IMU sample from then on is stamped 2 s
# later than it was taken. Expected: the executive refuses samples stamped
# further ahead of its clock than supervisor.imu_timeout (the estimator
# refuses them too), the IMU watchdog trips -> land at once -> disarm on the
# ground. Before, the watchdog took the future stamps as fresh for as long
# as the jump: the estimator's IMU gap held, then landed 3 s later on a
# frozen attitude; the vehicle drifted 35 m, never over its landing spot,
# never descending, and collided.
include: base.yaml
name: fault_clock_jump
faults:
  - {type: clock_jump, at: 12.0, offset: 2.0}
