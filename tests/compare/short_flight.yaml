# A flight short enough for the test suite (tests/compare): the control
# experiment's open yard and wind, one target commanded straight, then land.
include: ../../configs/control_test.yaml
name: short_flight
mission:
  name: short_flight
  max_time: 40
  tasks:
    - {type: takeoff, altitude: 1.5}
    - {type: goto, direct: true, position: [1, 0, 1.5], tolerance: 0.3}
    - {type: land}
