# As hung_control.yaml, with the estimator's state() the call that hangs.
include: base.yaml
name: fault_hung_estimation
faults:
  - {type: plugin_hang, slot: estimation, at: 12.0, hang: 8.0}
