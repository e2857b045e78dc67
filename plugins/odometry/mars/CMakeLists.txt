# plugins/odometry/mars: MARS surfel LiDAR odometry (the paper's method), plus
# small libraries shared with the gicp baseline and the offline tools:
#   kestrel_odom_common  input checks every odometry plugin applies
#   kestrel_odom_synth   synthetic spinning-LiDAR sweeps of box worlds (tests, benchmarks)
# kestrel_odom_eval (pose files, ATE and RPE as evo computes them) lives in
# tools/scanio: the kestrel CLI needs it whether or not this folder is built.
set(_kestrel_inc ${PROJECT_SOURCE_DIR}/framework/plugin/include)

add_library(kestrel_odom_common STATIC common/scan_checks.cpp common/degeneracy.cpp common/input_filter.cpp)
target_include_directories(kestrel_odom_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common ${_kestrel_inc})
target_link_libraries(kestrel_odom_common PUBLIC Eigen3::Eigen Kestrel::plugin)  # isolated_returns
kestrel_warnings(kestrel_odom_common)

add_library(kestrel_odom_synth STATIC synth/synthetic_lidar.cpp synth/flight.cpp)
target_include_directories(kestrel_odom_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/synth ${_kestrel_inc})
target_link_libraries(kestrel_odom_synth PUBLIC Eigen3::Eigen)
kestrel_warnings(kestrel_odom_synth)

if(KESTREL_BUILD_TESTS)
  kestrel_add_gtest(odom_eval_test SOURCES test/test_eval.cpp test/test_scan_checks.cpp test/test_input_filter.cpp
    LIBS kestrel_odom_eval kestrel_odom_common kestrel_odom_synth)
endif()

if(NOT KESTREL_WITH_CERES)
  return()
endif()
find_package(Ceres QUIET)
if(NOT Ceres_FOUND)
  message(STATUS "odometry/mars: Ceres not found, plugin skipped")
  return()
endif()

add_library(kestrel_mars_core STATIC
  core/surfel_map.cpp core/mars_config.cpp core/registration.cpp core/spline_costs.cpp core/sweep_stream.cpp
  core/mars_odometry.cpp core/coarse_align.cpp core/pair_registration.cpp)
target_include_directories(kestrel_mars_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(kestrel_mars_core PUBLIC kestrel_odom_common Kestrel::plugin Ceres::ceres Eigen3::Eigen
  Threads::Threads)
kestrel_warnings(kestrel_mars_core)

kestrel_add_plugin(mars odometry SOURCES mars_plugin.cpp LIBS kestrel_mars_core)
# The slot's contract (framework/testing): the test conformance_odometry_mars.
kestrel_add_conformance_test(mars odometry)

# Both odometry plugins through the plugin ABI (gicp is skipped when not built).
kestrel_add_gtest(odometry_plugins_test SOURCES test/test_odometry_plugins.cpp
  LIBS Kestrel::framework kestrel_odom_synth)
if(TARGET odometry_plugins_test)
  add_dependencies(odometry_plugins_test kestrel_odometry_mars)
  if(TARGET kestrel_odometry_gicp)
    add_dependencies(odometry_plugins_test kestrel_odometry_gicp)
  endif()
endif()

# kestrel odometry end to end (CLI, loader, scan files, deskewed output).
kestrel_add_gtest(offline_odometry_test SOURCES test/test_offline_odometry.cpp
  LIBS kestrel_scanio kestrel_odom_synth)
if(TARGET offline_odometry_test)
  target_include_directories(offline_odometry_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/scanio/test)
  target_compile_definitions(offline_odometry_test PRIVATE KESTREL_CLI="$<TARGET_FILE:kestrel>")
  add_dependencies(offline_odometry_test kestrel kestrel_odometry_mars)
  if(TARGET kestrel_odometry_gicp)
    add_dependencies(offline_odometry_test kestrel_odometry_gicp)
  endif()
endif()

kestrel_add_gtest(mars_test
  SOURCES test/test_surfels.cpp test/test_spline.cpp test/test_spline_costs.cpp test/test_registration.cpp
    test/test_mars_odometry.cpp test/test_pair_registration.cpp
  LIBS kestrel_mars_core kestrel_odom_synth kestrel_odom_eval)

if(KESTREL_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    set(_bench_libs kestrel_mars_core kestrel_odom_synth kestrel_odom_eval)
    set(_bench_defs "")
    if(TARGET kestrel_gicp_core)
      list(APPEND _bench_libs kestrel_gicp_core)
      set(_bench_defs KESTREL_BENCH_WITH_GICP=1)
    endif()
    add_executable(bench_odometry bench/bench_odometry.cpp)
    target_link_libraries(bench_odometry PRIVATE ${_bench_libs} benchmark::benchmark)
    target_compile_definitions(bench_odometry PRIVATE ${_bench_defs})
    set_target_properties(bench_odometry PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(bench_odometry)
    # The 2-minute accuracy sequences (ATE, drift, MARS vs GICP): a long run, not a ctest.
    add_executable(eval_odometry_sequences bench/eval_sequences.cpp)
    target_link_libraries(eval_odometry_sequences PRIVATE ${_bench_libs})
    target_compile_definitions(eval_odometry_sequences PRIVATE ${_bench_defs})
    set_target_properties(eval_odometry_sequences PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(eval_odometry_sequences)
  endif()
endif()
