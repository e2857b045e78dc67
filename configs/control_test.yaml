# The paper's control experiment (Sec. 4-B, Fig. 7): five targets in an open
# yard commanded straight to the controller, each reached without overshoot
# and held for several seconds, in gusty wind.
include: paper_pipeline.yaml
name: control_test
world: worlds/control_test.yaml
hardware:
  plugin: sim
  params:
    wind_mean: [1.0, 0.5, 0.0]
    wind_gust_sigma: 1.0
control:
  plugin: time_optimal
  params:
    latency: 0.1     # s: state estimate age at the command (odometry + EKF), predicted away
    smoothing: 0.1   # s: against the estimate's noise at the target (no chatter while holding)
mission:
  name: control_test
  max_time: 260
  tasks:
    - {type: takeoff, altitude: 2.0}
    - {type: goto, direct: true, position: [3, 0, 2], tolerance: 0.1, settle: 1.0}
    - {type: hover, duration: 5}
    - {type: goto, direct: true, position: [3, 3, 2.5], tolerance: 0.1, settle: 1.0}
    - {type: hover, duration: 5}
    - {type: goto, direct: true, position: [0, 4, 2], tolerance: 0.1, settle: 1.0}
    - {type: hover, duration: 5}
    - {type: goto, direct: true, position: [-2, 1, 3], tolerance: 0.1, settle: 1.0}
    - {type: hover, duration: 5}
    - {type: goto, direct: true, position: [0, 0, 2], tolerance: 0.1, settle: 1.0}
    - {type: hover, duration: 5}
    - {type: land}
