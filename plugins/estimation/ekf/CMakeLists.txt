# EKF state estimation (paper 3.E): core library, estimation plugin, tests, benchmark.
add_library(kestrel_ekf_core STATIC ekf.cpp motion_model.cpp yaw_offset.cpp input_checks.cpp)
target_include_directories(kestrel_ekf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Header-only framework types (types.hpp); no plugin machinery.
target_include_directories(kestrel_ekf_core PUBLIC $<TARGET_PROPERTY:Kestrel::framework,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(kestrel_ekf_core PUBLIC Eigen3::Eigen)
kestrel_warnings(kestrel_ekf_core)

kestrel_add_plugin(ekf estimation SOURCES ekf_plugin.cpp LIBS kestrel_ekf_core)

if(KESTREL_BUILD_TESTS)
  add_library(kestrel_ekf_testdata STATIC test/synthetic_flight.cpp)
  target_link_libraries(kestrel_ekf_testdata PUBLIC kestrel_ekf_core)
  kestrel_warnings(kestrel_ekf_testdata)
endif()
kestrel_add_gtest(ekf_test SOURCES test/ekf_accuracy_test.cpp test/ekf_hover_test.cpp test/ekf_input_test.cpp
  test/ekf_model_test.cpp
  LIBS kestrel_ekf_testdata)

# With the simulator's IMU model, when the simulator library is part of the build.
if(TARGET kestrel_sim)
  kestrel_add_gtest(ekf_sim_test SOURCES test/ekf_sim_imu_test.cpp LIBS kestrel_ekf_testdata kestrel_sim)
endif()

# The plugin as the executive sees it: loaded with dlopen, configured with its schema's defaults.
kestrel_add_gtest(ekf_plugin_test SOURCES test/ekf_plugin_test.cpp LIBS Kestrel::framework ${CMAKE_DL_LIBS})
if(TARGET ekf_plugin_test)
  add_dependencies(ekf_plugin_test kestrel_estimation_ekf)
endif()

if(KESTREL_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_ekf bench/bench_ekf.cpp)
    target_link_libraries(bench_ekf PRIVATE kestrel_ekf_core benchmark::benchmark)
    set_target_properties(bench_ekf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(bench_ekf)
  endif()
endif()
