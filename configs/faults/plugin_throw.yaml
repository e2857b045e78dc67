# The mapping plugin throws from every insert for 1 s. Expected: each throw is
# logged -> hold; it steps cleanly again for 1 s -> nominal, mission finishes.
include: base.yaml
name: fault_plugin_throw
faults:
  - {type: plugin_throw, slot: mapping, at: 12.0, duration: 1.0}
