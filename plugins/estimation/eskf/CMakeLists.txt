# Error-state EKF (issue 29): core library, estimation plugin, tests.
# Shares kestrel_estimation_common (input checks, late-input replay) with plugins/estimation/ekf.
add_library(kestrel_eskf_core STATIC eskf.cpp eskf_config.cpp error_state.cpp measurements.cpp)
target_include_directories(kestrel_eskf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_eskf_core PUBLIC kestrel_estimation_common Eigen3::Eigen)
kestrel_warnings(kestrel_eskf_core)

kestrel_add_plugin(eskf estimation SOURCES eskf_plugin.cpp LIBS kestrel_eskf_core)
# The slot's contract (framework/testing): the test conformance_estimation_eskf.
kestrel_add_conformance_test(eskf estimation)

# Tests fly the estimators' synthetic flights (plugins/estimation/ekf/test) with the simulator's IMU model.
if(TARGET kestrel_estimation_simdata)
  add_library(kestrel_eskf_testrun STATIC test/consistency_run.cpp)
  target_link_libraries(kestrel_eskf_testrun PUBLIC kestrel_eskf_core kestrel_estimation_simdata)
  kestrel_warnings(kestrel_eskf_testrun)
  kestrel_add_gtest(eskf_test SOURCES test/eskf_consistency_test.cpp test/eskf_flight_test.cpp
    LIBS kestrel_eskf_testrun kestrel_ekf_core)
endif()

# bench_ekf: cost per input of both estimators, the paper's ekf and this one, at the paper's rates.
if(KESTREL_BUILD_BENCH AND TARGET kestrel_ekf_core)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_ekf bench/bench_ekf.cpp)
    target_link_libraries(bench_ekf PRIVATE kestrel_ekf_core kestrel_eskf_core benchmark::benchmark)
    set_target_properties(bench_ekf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(bench_ekf)
  endif()
endif()
