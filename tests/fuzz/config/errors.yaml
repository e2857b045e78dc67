include: base.yaml
seed: -3
sead: 4
rates: {scan: 0, planner: 3}
mapping: {plugin: voxel_window, params: {resolution: fast, window_scans: [1, 2]}}
mission: {name: m, tasks: {type: land}}
