# The planner never again finishes within its budget. Expected: hold, retrying;
# still nothing after `hold_timeout` -> land where it holds.
include: base.yaml
name: fault_planner_overrun
faults:
  - {type: planner_overrun, at: 6.0, duration: 1000}
