# The mission's goal lies inside a shipping container. A LiDAR map sees only
# the container's walls, so the goal itself looks free (unobserved space is
# planned through optimistically) and the planner keeps returning its best
# partial plan towards it. Expected: the vehicle stops short at the walls,
# the goto times out, the mission fails -> land. Never a collision.
include: base.yaml
name: fault_goal_in_obstacle
mission:
  name: fault_goal_in_obstacle
  max_time: 120
  tasks:
    - {type: takeoff, altitude: 1.5}
    - {type: goto, position: [12, -15, 1.3], yaw: 0.0, tolerance: 0.3, timeout: 40}   # inside the container at (12, -15)
    - {type: land}
