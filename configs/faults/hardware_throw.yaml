# The hardware plugin throws from advance() for 1 s, as a broken autopilot
# link would (issue 24). Expected: the error is logged and the supervisor
# lands at once (hardware_error); with the link back the landing completes
# and the vehicle disarms on the ground. Before, the first throw ended the
# flight loop in the air, with no landing.
include: base.yaml
name: fault_hardware_throw
faults:
  - {type: plugin_throw, slot: hardware, at: 12.0, duration: 1.0}
