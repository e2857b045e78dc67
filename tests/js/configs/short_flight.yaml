# A short flight for the MCAP and the stalled-client tests: take off, one
# planned goto, a short hover, land. Ground-truth odometry keeps it fast.
include: ../../../configs/variants/control_test_ground_truth.yaml
name: short_flight
world: ../../../configs/worlds/control_test.yaml
supervisor:
  geofence_min: [-12, -12, -1]
  geofence_max: [12, 12, 6]
mission:
  name: short_flight
  max_time: 120
  tasks:
    - {type: takeoff, altitude: 1.5}
    - {type: goto, position: [2, 1, 1.5], tolerance: 0.2, settle: 0.5}   # planned: a /planned_path
    - {type: hover, duration: 2}
    - {type: land}
recorder:
  scan_decimation: 10
  mcap_chunk_kb: 64   # many chunks, so that a cut file keeps several
