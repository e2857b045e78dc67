# `kestrel compare`: its statistics, OMPL's benchmark log format, portable
# draws; and the log a real compare writes read by OMPL's own tool.
kestrel_add_gtest(framework_compare_stats_test SOURCES compare_stats_test.cpp ompl_benchmark_log_test.cpp
  portable_random_test.cpp LIBS kestrel_offline)

# OMPL's own ompl_benchmark_statistics reads the logs a real compare writes.
if(KESTREL_BUILD_TESTS AND TARGET kestrel_planning_lattice AND TARGET kestrel_planning_ompl)
  find_package(Python3 COMPONENTS Interpreter)
  add_test(NAME framework_compare_ompl_benchmark_log
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ompl_log.py $<TARGET_FILE:kestrel>
      ${CMAKE_CURRENT_SOURCE_DIR}/small_compare.yaml ${CMAKE_BINARY_DIR}/tests/compare_ompl_log)
  set_tests_properties(framework_compare_ompl_benchmark_log PROPERTIES TIMEOUT 300
    ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
endif()
