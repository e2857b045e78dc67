# plugins/hardware/sim: the simulated MAV (libkestrel_sim) as the `sim` hardware plugin.
# The method lives in sim/ (libkestrel_sim); this folder only adapts it.
if(NOT TARGET kestrel_sim)
  message(STATUS "plugins/hardware/sim skipped: libkestrel_sim is not built (KESTREL_WITH_SIM=OFF)")
  return()
endif()
kestrel_add_plugin(sim hardware SOURCES sim_plugin.cpp LIBS kestrel_sim)
# The slot's contract (framework/testing): the test conformance_hardware_sim.
kestrel_add_conformance_test(sim hardware WORLD ${CMAKE_SOURCE_DIR}/configs/worlds/control_test.yaml)

kestrel_add_gtest(sim_hardware_test SOURCES test/sim_hardware_test.cpp LIBS Kestrel::framework)
if(TARGET sim_hardware_test)
  add_dependencies(sim_hardware_test kestrel_hardware_sim)
endif()

# End to end through the executive with the framework's test plugins (tests/plugins,
# added after plugins/: add_dependencies resolves them at generate time).
if(KESTREL_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/plugins/pd_control.cpp)
  set(_sim_test_plugins ${CMAKE_BINARY_DIR}/tests/plugins)
  if(DEFINED KESTREL_TEST_PLUGIN_DIR)
    set(_sim_test_plugins ${KESTREL_TEST_PLUGIN_DIR})
  endif()
  kestrel_add_gtest(sim_flight_test SOURCES test/sim_flight_test.cpp LIBS Kestrel::framework)
  target_compile_definitions(sim_flight_test PRIVATE KESTREL_TEST_PLUGIN_DIR="${_sim_test_plugins}")
  add_dependencies(sim_flight_test kestrel_hardware_sim kestrel_odometry_ground_truth
    kestrel_mapping_point_map kestrel_estimation_passthrough kestrel_planning_straight_line
    kestrel_tracking_follow kestrel_control_pd)
endif()
