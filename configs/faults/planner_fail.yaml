# The planner finds no solution for 3 s. Expected: after `planner_failures`
# failed plans -> hold, retrying from the hover; the planner recovers ->
# nominal, and the mission finishes.
include: base.yaml
name: fault_planner_fail
faults:
  - {type: planner_fail, at: 6.0, duration: 3.0}
