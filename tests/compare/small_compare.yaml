# A compare small enough for the test suite (tests/compare): two planners on
# one paper world at two seeds, and a goal outside the world that every
# planner must fail (the failed runs of the OMPL log and the statistics).
name: small_compare
seeds: [1, 2]
replan_ahead: 1.0
budget: 0.5
max_replans: 60
planners:
  lattice_uniform:
    plugin: lattice
    params: {lattice: uniform, search: astar, v_max: 1.0, heuristic_weight: 1.2}
  ompl_rrt_connect:
    plugin: ompl
    params: {planner: rrtconnect, v_max: 1.0}
problems:
  - {name: indoor_gate_in, world: ../../configs/worlds/indoor_gate.yaml, start: [-8, 10, 1.5], goal: [16, 10, 2.5]}
  - {name: out_of_bounds, world: ../../configs/worlds/indoor_gate.yaml, start: [-8, 10, 1.5], goal: [16, 10, 500]}
