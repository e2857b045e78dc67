# A compare of the mapping slot small enough for the test suite
# (tests/compare/check_slot_compare.py): two maps on a short flight at two
# seeds. Both trace beams to 15 m only: OctoMap's inserts are what costs here.
name: slot_compare
slot: mapping
seeds: [1, 2]
variants:
  voxel_window:
    plugin: voxel_window
    latency: 0.1
    params: {resolution: 0.25, window_scans: 30, self_filter_radius: 0.7, max_range: 15}
  octomap:
    plugin: octomap
    latency: 0.1
    params: {resolution: 0.25, self_filter_radius: 0.7, max_range: 15}
missions: [short_flight.yaml]
