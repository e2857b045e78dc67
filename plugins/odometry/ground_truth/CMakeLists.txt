# plugins/odometry/ground_truth: sim-only odometry that reports the true pose
# with configurable noise and drift, for isolating modules in A/B runs.

# The noise/drift model: no plugin machinery, tested directly.
add_library(kestrel_ground_truth_core STATIC truth_corruptor.cpp)
target_include_directories(kestrel_ground_truth_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/framework/plugin/include)
target_link_libraries(kestrel_ground_truth_core PUBLIC Eigen3::Eigen)
kestrel_warnings(kestrel_ground_truth_core)

kestrel_add_plugin(ground_truth odometry SOURCES ground_truth_plugin.cpp LIBS kestrel_ground_truth_core)
# The slot's contract (framework/testing): the test conformance_odometry_ground_truth.
kestrel_add_conformance_test(ground_truth odometry)

kestrel_add_gtest(ground_truth_core_test SOURCES test/truth_corruptor_test.cpp LIBS kestrel_ground_truth_core)
# The plugin against the real simulator's truth, when the simulator is built.
if(TARGET kestrel_sim)
  kestrel_add_gtest(ground_truth_test SOURCES test/ground_truth_plugin_test.cpp
    LIBS kestrel_sim Kestrel::framework)
  if(TARGET ground_truth_test)
    add_dependencies(ground_truth_test kestrel_odometry_ground_truth)
  endif()
endif()
