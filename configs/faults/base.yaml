# The flight every fault scenario breaks: in the open yard of the control
# test, take off, fly 12 m east through the planner, come back and land. The
# paper pipeline, with the simulator's ground-truth odometry (1 cm noise) so
# that a scenario flies in seconds; the faults themselves come from the files
# beside this one (docs/faults.md lists them with their expected outcome).
include: ../paper_pipeline.yaml
name: fault_base
world: ../worlds/control_test.yaml
odometry:
  plugin: ground_truth
  latency: 0.05
  params:
    position_noise: 0.01
planning:
  params:
    lattice: multiresolution
    search: level_astar
mission:
  name: fault_base
  max_time: 120
  tasks:
    - {type: takeoff, altitude: 1.5}
    - {type: goto, position: [12, 0, 1.5], yaw: 0.0, tolerance: 0.3}
    - {type: goto, position: [0, 0, 1.5], yaw: 0.0, tolerance: 0.3}
    - {type: land}
