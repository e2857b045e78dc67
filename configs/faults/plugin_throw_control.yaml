# The controller throws from every step for 0.5 s. Expected: the executive
# sends the level-hover command in its place and logs each throw -> hold;
# clean steps for 1 s -> nominal, the mission finishes.
include: base.yaml
name: fault_plugin_throw_control
faults:
  - {type: plugin_throw, slot: control, at: 12.0, duration: 0.5}
