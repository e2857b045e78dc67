# The operator-console test flight: the control-test yard with ground-truth
# odometry (fast, deterministic), a geofence the goals are checked against,
# and a mission that waits in hover for the operator's goal and land command.
include: ../../../configs/variants/control_test_ground_truth.yaml
name: live_operator
world: ../../../configs/worlds/control_test.yaml
supervisor:
  geofence_min: [-12, -12, -1]
  geofence_max: [12, 12, 6]
mission:
  name: live_operator
  max_time: 300
  tasks:
    - {type: takeoff, altitude: 1.5}
    - {type: hover, duration: 120}   # superseded by the operator's goal
    - {type: hover, duration: 120}   # where the operator's land command finds it
    - {type: land}
recorder:
  scan_decimation: 5
