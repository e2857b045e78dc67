# As hung_control.yaml, with the estimator's state() the call that hangs.
include: base.yaml
name: fault_hung_estimation
faults:
  - {type: plugin_hang, slot: estimation, at: 12.0, hang: 8.0}
supervisor:
  watchdog_timeout_simulated: 5  # the real-time default: a simulated clock's 30 s would outlast the hang
