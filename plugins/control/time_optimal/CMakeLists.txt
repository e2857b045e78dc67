# Time-optimal jerk-limited MPC (paper 3.H): core library, control plugin, tests, benchmark.
find_package(Boost 1.70 REQUIRED)  # header-only: TOMS 748 root bracketing (the easing family)
add_library(kestrel_time_optimal_core STATIC
  jerk_profile.cpp axis_problem.cpp axis_solver.cpp synchronised.cpp yaw_profile.cpp mpc.cpp)
target_include_directories(kestrel_time_optimal_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_time_optimal_core PUBLIC Eigen3::Eigen PRIVATE Boost::boost)
kestrel_warnings(kestrel_time_optimal_core)
# sqrt without errno: otherwise every square root of the root finders' inner
# loop carries a branch to the library call that would set it (never read).
target_compile_options(kestrel_time_optimal_core PRIVATE -fno-math-errno)

kestrel_add_plugin(time_optimal control SOURCES time_optimal_plugin.cpp LIBS kestrel_time_optimal_core)
# The slot's contract (framework/testing): the test conformance_control_time_optimal.
kestrel_add_conformance_test(time_optimal control)

kestrel_add_gtest(time_optimal_test
  SOURCES test/reference_solver.cpp test/axis_solver_test.cpp test/random_profiles_test.cpp
          test/synchronised_test.cpp test/mpc_test.cpp
  LIBS kestrel_time_optimal_core Eigen3::Eigen)

if(KESTREL_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_time_optimal bench/bench_time_optimal.cpp)
    target_link_libraries(bench_time_optimal PRIVATE kestrel_time_optimal_core benchmark::benchmark)
    set_target_properties(bench_time_optimal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(bench_time_optimal)
  endif()
endif()

kestrel_add_gtest(time_optimal_plugin_test SOURCES test/plugin_test.cpp LIBS Kestrel::framework)
if(TARGET time_optimal_plugin_test)
  add_dependencies(time_optimal_plugin_test kestrel_control_time_optimal)
endif()

# The MPC against the simulator's rigid body, a plant it does not model (issue 23).
if(TARGET kestrel_sim)
  kestrel_add_gtest(time_optimal_rigid_body_test SOURCES test/mpc_rigid_body_test.cpp
    LIBS kestrel_time_optimal_core kestrel_sim Eigen3::Eigen)
endif()
