# Framework and end-to-end tests (plugin tests live beside each plugin).
add_subdirectory(plugins)
add_subdirectory(broken)
add_subdirectory(faults)
add_subdirectory(missions)
add_subdirectory(real_data)
add_subdirectory(compare)

set(_fw_libs Kestrel::framework yaml-cpp)
kestrel_add_gtest(framework_params_test SOURCES framework/params_test.cpp framework/trajectory_test.cpp framework/mixed_pixels_test.cpp
  framework/trajectory_guard_test.cpp LIBS ${_fw_libs})
# The map's scan filters against the simulator's LiDAR, smoke and artefacts.
kestrel_add_gtest(framework_scan_filters_sim_test SOURCES framework/scan_filters_sim_test.cpp LIBS ${_fw_libs} kestrel_sim)
kestrel_add_gtest(framework_loader_test SOURCES framework/loader_test.cpp LIBS ${_fw_libs})
kestrel_add_gtest(framework_config_test SOURCES framework/config_test.cpp LIBS ${_fw_libs})
kestrel_add_gtest(framework_supervisor_test SOURCES framework/supervisor_test.cpp framework/imu_response_test.cpp framework/imu_drift_test.cpp LIBS ${_fw_libs})
kestrel_add_gtest(framework_recorder_test SOURCES framework/recorder_test.cpp LIBS ${_fw_libs})
kestrel_add_gtest(framework_executive_test SOURCES framework/executive_test.cpp LIBS ${_fw_libs})
# The flight loop's worker threads and land detector (private headers of the framework) and the plugins' pool.
kestrel_add_gtest(framework_slot_worker_test SOURCES framework/slot_worker_test.cpp framework/worker_pool_test.cpp
  framework/land_detector_test.cpp framework/map_truth_test.cpp framework/landing_spot_test.cpp framework/goal_relaxation_test.cpp framework/loop_watchdog_test.cpp framework/context_threads_test.cpp LIBS ${_fw_libs})
if(TARGET framework_slot_worker_test)
  target_include_directories(framework_slot_worker_test PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
endif()
# The flight-mode table (a private header of the framework) against its specification.
kestrel_add_gtest(framework_flight_mode_test SOURCES framework/flight_mode_test.cpp LIBS ${_fw_libs})
if(TARGET framework_flight_mode_test)
  target_include_directories(framework_flight_mode_test PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
endif()
foreach(t framework_params_test framework_loader_test framework_config_test framework_supervisor_test framework_recorder_test framework_executive_test)
  if(TARGET ${t})
    add_dependencies(${t} kestrel_broken_plugins kestrel_hardware_testbed kestrel_odometry_truth_echo
      kestrel_mapping_point_map kestrel_estimation_passthrough kestrel_planning_straight_line
      kestrel_tracking_follow kestrel_control_pd kestrel)
    target_compile_definitions(${t} PRIVATE KESTREL_TEST_PLUGIN_DIR="${KESTREL_TEST_PLUGIN_DIR}"
      KESTREL_BROKEN_DIR="${KESTREL_BROKEN_DIR}" KESTREL_CLI="$<TARGET_FILE:kestrel>")
  endif()
endforeach()

# The out-of-tree example plugin, built against the installed package, its
# conformance suite run, installed and flown (with the framework's test plugins).
if(KESTREL_BUILD_TESTS)
  add_test(NAME framework_out_of_tree_plugin
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
      -DWORK_DIR=${CMAKE_BINARY_DIR}/tests/oot -DCTEST=${CMAKE_CTEST_COMMAND} -DTEST_PLUGINS=${KESTREL_TEST_PLUGIN_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/oot/run_oot_test.cmake)
  kestrel_test_timeout(framework_out_of_tree_plugin 600)
endif()

# Campaign shards as an array job on a real single-node Slurm (munged,
# slurmctld and slurmd started and stopped by the test), merged, against the
# one-machine run. Serial: it flies 8 short flights on every core.
if(KESTREL_BUILD_TESTS AND TARGET kestrel_planning_lattice AND TARGET kestrel_mapping_voxel_window)
  add_test(NAME framework_campaign_slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/campaign_slurm.sh $<TARGET_FILE:kestrel> ${CMAKE_SOURCE_DIR}
      ${CMAKE_BINARY_DIR}/tests/campaign_slurm)
  set_tests_properties(framework_campaign_slurm PROPERTIES RUN_SERIAL TRUE
    ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
  kestrel_test_timeout(framework_campaign_slurm 900)
endif()
