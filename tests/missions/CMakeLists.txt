# Mission-level tests: a config of configs/ flown through the executive on the
# real plugins, its recording read back and held to the paper's figures.
set(_mission_plugins kestrel_hardware_sim kestrel_odometry_ground_truth kestrel_odometry_mars kestrel_mapping_voxel_window
  kestrel_estimation_ekf kestrel_estimation_eskf kestrel_planning_lattice kestrel_tracking_waypoint_sampler kestrel_control_time_optimal)
set(_have_all TRUE)
foreach(p ${_mission_plugins})
  if(NOT TARGET ${p})
    set(_have_all FALSE)
  endif()
endforeach()
# KESTREL_ONLY_PLUGINS may leave some out: then there is nothing to fly.
if(_have_all)
  kestrel_add_gtest(control_test_flight_test ONE_PROCESS SOURCES control_test_flight_test.cpp LIBS Kestrel::framework)
  kestrel_add_gtest(indoor_gate_flight_test ONE_PROCESS SOURCES indoor_gate_flight_test.cpp LIBS Kestrel::framework)
  kestrel_add_gtest(outdoor_passage_flight_test ONE_PROCESS SOURCES outdoor_passage_flight_test.cpp LIBS Kestrel::framework)
  kestrel_add_gtest(attitude_error_flight_test ONE_PROCESS SOURCES attitude_error_flight_test.cpp LIBS Kestrel::framework)
  foreach(t control_test_flight_test indoor_gate_flight_test outdoor_passage_flight_test attitude_error_flight_test)
    if(TARGET ${t})
      add_dependencies(${t} ${_mission_plugins})
    endif()
  endforeach()
endif()

# A campaign flown by `kestrel campaign` and held to its check script
# (check_<probe>.cmake, with run_campaign.cmake): missions_<probe>_campaign.
function(kestrel_campaign_check probe timeout)
  add_test(NAME missions_${probe}_campaign
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DSOURCE=${CMAKE_SOURCE_DIR}
      -DWORK=${CMAKE_BINARY_DIR}/tests/${probe} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_${probe}.cmake)
  set_tests_properties(missions_${probe}_campaign PROPERTIES ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
  kestrel_test_timeout(missions_${probe}_campaign ${timeout})
endfunction()
if(_have_all AND KESTREL_BUILD_TESTS)
  kestrel_campaign_check(attitude_probe 1200)  # issue 29: 5 seeds over the paper missions at a flight controller's attitude error
  kestrel_campaign_check(tunnel_probe 900)     # issue 23: 3 seeds, degenerate odometry flown on, a stuck estimate landed
endif()
