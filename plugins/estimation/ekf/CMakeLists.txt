# EKF state estimation (paper 3.E): core library, estimation plugin, tests, benchmark.
#   kestrel_estimation_common  input checks, late-input replay, health and the slot adapter every
#                              estimator uses (eskf too)
#   kestrel_ekf_core           the paper's EKF, no plugin machinery
add_library(kestrel_estimation_common STATIC common/input_checks.cpp common/filter_health.cpp)
target_include_directories(kestrel_estimation_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
# Header-only framework types (types.hpp); no plugin machinery.
target_include_directories(kestrel_estimation_common PUBLIC
  $<TARGET_PROPERTY:Kestrel::plugin,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(kestrel_estimation_common PUBLIC Eigen3::Eigen)
kestrel_warnings(kestrel_estimation_common)

add_library(kestrel_ekf_core STATIC ekf.cpp motion_model.cpp yaw_offset.cpp)
target_include_directories(kestrel_ekf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_ekf_core PUBLIC kestrel_estimation_common)
kestrel_warnings(kestrel_ekf_core)

kestrel_add_plugin(ekf estimation SOURCES ekf_plugin.cpp LIBS kestrel_ekf_core)
# The slot's contract (framework/testing): the test conformance_estimation_ekf.
kestrel_add_conformance_test(ekf estimation)

if(KESTREL_BUILD_TESTS)
  # Synthetic flights and sensors for every estimator's tests (no filter in it).
  add_library(kestrel_ekf_testdata STATIC test/synthetic_flight.cpp)
  target_include_directories(kestrel_ekf_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(kestrel_ekf_testdata PUBLIC kestrel_estimation_common)
  kestrel_warnings(kestrel_ekf_testdata)
endif()
kestrel_add_gtest(ekf_test SOURCES test/ekf_accuracy_test.cpp test/ekf_hover_test.cpp test/ekf_input_test.cpp
  test/ekf_model_test.cpp
  LIBS kestrel_ekf_testdata kestrel_ekf_core)

# With the simulator's IMU model, when the simulator library is part of the build.
if(TARGET kestrel_sim AND KESTREL_BUILD_TESTS)
  add_library(kestrel_estimation_simdata STATIC test/sim_imu_events.cpp)
  target_link_libraries(kestrel_estimation_simdata PUBLIC kestrel_ekf_testdata kestrel_sim)
  kestrel_warnings(kestrel_estimation_simdata)
  kestrel_add_gtest(ekf_sim_test SOURCES test/ekf_sim_imu_test.cpp LIBS kestrel_estimation_simdata kestrel_ekf_core)
endif()

# Both estimation plugins (ekf, eskf) as the executive sees them: loaded through the framework's loader,
# configured with their schema's defaults.
kestrel_add_gtest(estimation_plugin_test SOURCES test/estimation_plugin_test.cpp LIBS Kestrel::framework)
if(TARGET estimation_plugin_test)
  add_dependencies(estimation_plugin_test kestrel_estimation_ekf kestrel_estimation_eskf)
endif()

# bench_ekf (both estimators) is built in plugins/estimation/eskf.
