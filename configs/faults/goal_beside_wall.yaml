# The mission's goal lies 0.9 m from the long side of a shipping container,
# inside the lattice's d_min of 1 m: no planner can end a trajectory there.
# Expected: the goal is moved within the goto's relax (0.5 m) to the nearest
# point that keeps the clearance, the goto is reached there with the move
# named in its result, and the mission finishes (docs/architecture.md, The
# mission). With relax: 0 the planner refuses it: planner_failing, hold, land.
include: base.yaml
name: fault_goal_beside_wall
mission:
  name: fault_goal_beside_wall
  max_time: 120
  tasks:
    - {type: takeoff, altitude: 1.5}
    # The container at (-14, 10) is 2.44 m wide: its side faces y = 8.78.
    - {type: goto, position: [-14, 7.88, 1.5], yaw: 0.0, tolerance: 0.3, timeout: 60}
    - {type: land}
