# A failsafe landing that starts 25 m up (issue 24): the planner stops
# finishing once the vehicle has climbed, so it holds, then lands. At the
# 0.5 m/s landing speed that takes 50 s, past the 30 s land_timeout. Expected:
# hold -> land, the overlong landing logged (land -> land) and continued ->
# disarm only at the touchdown, never in the air.
include: base.yaml
name: fault_high_landing
mission:
  name: fault_high_landing
  max_time: 180
  tasks:
    - {type: takeoff, altitude: 25.0}
    - {type: goto, position: [12, 0, 25.0], yaw: 0.0, tolerance: 0.3}
    - {type: goto, position: [0, 0, 25.0], yaw: 0.0, tolerance: 0.3}
    - {type: land}
faults:
  - {type: planner_overrun, at: 30.0, duration: 1000}
