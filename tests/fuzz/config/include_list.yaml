include: [base.yaml, base.yaml]
seed: 11
rates: {planner: 2, tracker: 10}
timing: {charge: fixed}
recorder: {scan_decimation: 10}
faults:
  - {type: lidar_dropout, at: 12.0, duration: 2.0}
  - {type: odometry_jump, at: 5}
