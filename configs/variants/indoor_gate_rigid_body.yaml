# The indoor_gate mission on the rigid-body vehicle (issue 23, item 4): four
# rotors with motor lags and a PX4-style attitude controller instead of the
# first-order lags the MPC assumes (docs/simulator.md, "Rigid-body dynamics").
include: ../indoor_gate.yaml
hardware:
  params:
    dynamics: rigid_body
