# Issue 29's probe: the robustness randomisation (1-2 deg attitude error,
# flight-controller biases, wind, LiDAR noise) over the three paper missions,
# 5 seeds each, flown with `kestrel campaign`: every run succeeds, none collides.
include(${CMAKE_CURRENT_LIST_DIR}/run_campaign.cmake)
kestrel_run_campaign(${SOURCE}/configs/campaign/attitude_probe.yaml 5)
set(good 0)
foreach(row IN LISTS rows)
  # world,kind,seed,success,failure,collisions,...
  if(row MATCHES "^\"[a-z_]+\",\"paper\",[0-9]+,true,\"\",0,")
    math(EXPR good "${good} + 1")
  else()
    message(SEND_ERROR "a probe run failed or collided: ${row}")
  endif()
endforeach()
if(NOT n EQUAL 15 OR NOT good EQUAL 15)
  message(FATAL_ERROR "${good} of ${n} probe runs succeeded without collision (15 expected)")
endif()
file(REMOVE_RECURSE ${WORK}/runs)  # 0.5 GB of recordings; campaign.csv and .json stay
