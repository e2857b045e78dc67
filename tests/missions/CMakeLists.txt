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

# Issue 29's 5-seed probe over the paper missions at a flight controller's attitude error.
if(_have_all AND KESTREL_BUILD_TESTS)
  add_test(NAME missions_attitude_probe_campaign
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DSOURCE=${CMAKE_SOURCE_DIR}
      -DWORK=${CMAKE_BINARY_DIR}/tests/attitude_probe -P ${CMAKE_CURRENT_SOURCE_DIR}/check_attitude_probe.cmake)
  set_tests_properties(missions_attitude_probe_campaign PROPERTIES
    ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
  kestrel_test_timeout(missions_attitude_probe_campaign 1200)
  # The tunnel, 2 seeds: degenerate odometry flown on, a stuck estimate landed (issue 23, item 7).
  add_test(NAME missions_tunnel_probe_campaign
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DSOURCE=${CMAKE_SOURCE_DIR}
      -DWORK=${CMAKE_BINARY_DIR}/tests/tunnel_probe -P ${CMAKE_CURRENT_SOURCE_DIR}/check_tunnel_probe.cmake)
  set_tests_properties(missions_tunnel_probe_campaign PROPERTIES
    ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
  kestrel_test_timeout(missions_tunnel_probe_campaign 900)
endif()
