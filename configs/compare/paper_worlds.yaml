# The planners on the paper's worlds at v_max = 1 m/s: from the start to the
# observation poses, replanned at 1 Hz (1 s ahead), on the worlds' static geometry.
name: paper_worlds
seeds: [1, 2, 3]
replan_ahead: 1.0
budget: 1.0
planners:
  # Both lattices with weighted A* (w = 1.2, cost at most 1.2x the search optimum):
  # at w = 1 A* floods the plateau the ground's obstacle cost leaves outdoors.
  lattice_uniform:
    plugin: lattice
    params: {lattice: uniform, search: astar, v_max: 1.0, heuristic_weight: 1.2}
  lattice_multires:
    plugin: lattice
    params: {lattice: multiresolution, search: level_astar, v_max: 1.0, heuristic_weight: 1.2}
  ompl_rrt_connect:
    plugin: ompl
    params: {planner: rrtconnect, v_max: 1.0}
  # OMPL's best geometric planner for path length, given 10x the lattice's
  # 20 ms replanning target per plan (it uses all the time it gets).
  ompl_informed_rrtstar_200ms:
    plugin: ompl
    params: {planner: informed_rrtstar, v_max: 1.0, time_limit: 0.2}
problems:
  - {name: indoor_gate_in, world: ../worlds/indoor_gate.yaml, start: [-8, 10, 1.5], goal: [16, 10, 2.5]}
  # Back out of the hall (the obstacle-blind 1D heuristic alone leads into a bug trap here).
  - {name: indoor_gate_out, world: ../worlds/indoor_gate.yaml, start: [16, 10, 2.5], goal: [-8, 10, 1.5]}
  - {name: outdoor_passage_t2, world: ../worlds/outdoor_passage.yaml, start: [-12, 2, 2.0], goal: [15, 2, 3.0]}
