include: base.yaml
name: seed_override
hardware:
  plugin: sim
  params:
    wind_mean: [1.0, 0.5, 0.0]
control:
  plugin: pd
  latency: 0.1
mission:
  name: seed
  max_time: 30
  tasks:
    - {type: takeoff, altitude: 2.0}
    - {type: goto, direct: true, position: [3, 0, 2], tolerance: 0.1, settle: 1.0}
    - {type: hover, duration: 5}
    - {type: land}
