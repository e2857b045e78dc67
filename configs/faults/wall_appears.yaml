# A wall rises across the planned path while the vehicle flies towards it.
# Expected: the map marks it, the next replan goes around or over it, no
# collision, mission finished.
include: base.yaml
name: fault_wall_appears
world: ../worlds/fault_wall.yaml
