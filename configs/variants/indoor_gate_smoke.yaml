# The indoor_gate mission in the smoke-filled hall (issue 23):
# configs/worlds/indoor_gate_smoke.yaml. Work in progress: the map and the
# planner are not yet told what smoke is (docs/simulator.md).
include: ../indoor_gate.yaml
world: ../worlds/indoor_gate_smoke.yaml
