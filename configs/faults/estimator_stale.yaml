# The estimator gives no valid state for 5 s (issue 24). Expected: its
# watchdog trips (estimator_stale) and the supervisor lands at once, by the
# blind descent: braking on the last estimate's velocity, level, descending
# open loop, not the controller flying on a frozen state; disarm on the
# ground once the estimate is back and sees it.
include: base.yaml
name: fault_estimator_stale
faults:
  - {type: estimator_stale, at: 14.0, duration: 5.0}
