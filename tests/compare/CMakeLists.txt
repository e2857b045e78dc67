# `kestrel compare`: its statistics, OMPL's benchmark log format, portable
# draws; and the log a real compare writes read by OMPL's own tool.
kestrel_add_gtest(framework_compare_stats_test SOURCES compare_stats_test.cpp ompl_benchmark_log_test.cpp
  portable_random_test.cpp LIBS kestrel_offline)

# A Python check that runs real compares: SCRIPT KESTREL CONFIG WORKDIR.
function(kestrel_compare_check name script config)
  find_package(Python3 COMPONENTS Interpreter)
  add_test(NAME ${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:kestrel>
      ${CMAKE_CURRENT_SOURCE_DIR}/${config} ${CMAKE_BINARY_DIR}/tests/${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
  kestrel_test_timeout(${name} 300)
endfunction()

# OMPL's own ompl_benchmark_statistics reads the logs a real compare writes.
if(KESTREL_BUILD_TESTS AND TARGET kestrel_planning_lattice AND TARGET kestrel_planning_ompl)
  kestrel_compare_check(framework_compare_ompl_benchmark_log check_ompl_log.py small_compare.yaml)
endif()

# A compare of another slot (mapping: voxel_window against octomap) on a short
# flight at two seeds, the config errors of a slot compare, and every shipped
# compare config loads (their plugins: the planners, both odometries, both maps).
if(KESTREL_BUILD_TESTS AND TARGET kestrel_mapping_voxel_window AND TARGET kestrel_mapping_octomap
   AND TARGET kestrel_odometry_gicp AND TARGET kestrel_planning_lattice AND TARGET kestrel_planning_ompl)
  kestrel_compare_check(framework_compare_any_slot check_slot_compare.py slot_compare.yaml)
endif()
