# The tunnel (configs/campaign/tunnel_probe.yaml), 3 seeds: the odometry is
# degenerate along the axis for most of the 120 m. The supervisor's policy
# (docs/faults.md) flies degenerate spells on and lands an estimate that
# sticks: no run collides, a failed run ends in a named failsafe, landed and
# disarmed, and the degeneracy bound does not cut these flights (the 20 s
# bound stopped every one of them 36-96 m in). Along the axis MARS holds to
# the estimator's IMU-carried position (degenerate_prior). All three reach
# the goal here: seed 2's, which the drifted map had put within the planner's
# d_min, is moved 0.4 m by the goto's relax (before, its planner failed 95 m
# in and it landed). At least 2 of 3 are asked for: the flights' drift is
# chaotic, and another machine's floating point may end one otherwise. A run
# that reaches the goal by the estimate and misses it by the truth fails
# (mission.goal_miss_fraction).
include(${CMAKE_CURRENT_LIST_DIR}/run_campaign.cmake)
kestrel_run_campaign(${SOURCE}/configs/campaign/tunnel_probe.yaml 3)
set(good 0)
set(errors 0)
foreach(row IN LISTS rows)
  # world,kind,seed,success,failure,collisions,...
  if(row MATCHES "^\"tunnel\",\"[a-z_]+\",[0-9]+,true,\"\",0,")
    math(EXPR good "${good} + 1")
  elseif(NOT row MATCHES "^\"tunnel\",\"[a-z_]+\",[0-9]+,false,\"[^\"]+\",0,")
    message(SEND_ERROR "a tunnel run collided or failed without a cause: ${row}")
    set(errors 1)
  endif()
endforeach()
# A run that fails ends as the policy says: a failsafe of the estimate or the
# planner, landed and disarmed. Not cut by the degeneracy bound, not left
# armed on the floor.
foreach(s 1 2 3)
  file(READ ${WORK}/runs/tunnel/${s}/summary.json summary)
  string(JSON ok GET "${summary}" success)
  if(ok)
    continue()
  endif()
  string(JSON nfs LENGTH "${summary}" failsafes)
  if(nfs EQUAL 0)  # e.g. a goal the estimate reached and the truth missed (mission.goal_miss_fraction)
    string(JSON cause GET "${summary}" failure)
  else()
    string(JSON cause GET "${summary}" failsafes 0 cause)
  endif()
  string(JSON mode GET "${summary}" flight_mode)
  if(NOT cause MATCHES "^(estimate_unresponsive|estimator_stale|planner_failing)" OR NOT mode STREQUAL "disarmed")
    message(SEND_ERROR "tunnel seed ${s} failed otherwise than by a named failsafe, landed: ${cause}, ends ${mode}")
    set(errors 1)
  endif()
endforeach()
if(NOT n EQUAL 3 OR good LESS 2)
  message(FATAL_ERROR "${good} of ${n} tunnel runs reached the goal (at least 2 expected)")
endif()
if(NOT errors)
  file(REMOVE_RECURSE ${WORK}/runs)  # kept for a look when the test fails
endif()
