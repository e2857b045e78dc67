# The mapping slot on the paper's missions (issue 27): the windowed voxel map
# against the OctoMap baseline at the same resolution, on the same flights.
# Figures per flight: map agreement (the share of occupied voxels that are
# not there, all and near the vehicle), insert time, memory, success,
# collisions. Both are charged the paper pipeline's 100 ms per sweep
# (timing.charge: fixed), so the flights compare the maps; the measured
# insert time is a figure.
name: mapping_voxel_octomap
slot: mapping
seeds: [1, 2, 3]
variants:
  voxel_window:
    plugin: voxel_window
    latency: 0.1
    params: {resolution: 0.25, window_scans: 30, self_filter_radius: 0.7}   # paper_pipeline.yaml + the realistic profile
  octomap:
    plugin: octomap
    latency: 0.1
    params: {resolution: 0.25, self_filter_radius: 0.7}
missions: [../control_test.yaml, ../indoor_gate.yaml, ../outdoor_passage.yaml]
