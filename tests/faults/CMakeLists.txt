# Fault scenarios on the real plugins (configs/faults/).
set(_needed kestrel_hardware_sim kestrel_odometry_ground_truth kestrel_mapping_voxel_window kestrel_estimation_ekf
  kestrel_planning_lattice kestrel_tracking_waypoint_sampler kestrel_control_time_optimal)
foreach(t IN LISTS _needed)
  if(NOT TARGET ${t})
    return()  # a partial build (KESTREL_ONLY_PLUGINS) without them
  endif()
endforeach()
kestrel_add_gtest(fault_scenarios_test SOURCES fault_scenarios_test.cpp LIBS Kestrel::framework)
add_dependencies(fault_scenarios_test ${_needed})
target_compile_definitions(fault_scenarios_test PRIVATE KESTREL_PLUGIN_DIR="${KESTREL_PLUGIN_OUTPUT_DIR}"
  KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
