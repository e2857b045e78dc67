# Waypoint sampler (paper 3.G): core library, tracking plugin, tests, benchmark.
add_library(kestrel_waypoint_sampler_core STATIC waypoint_sampler.cpp path_distance.cpp)
target_include_directories(kestrel_waypoint_sampler_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Header-only framework types (types.hpp, trajectory.hpp); no plugin machinery.
target_include_directories(kestrel_waypoint_sampler_core PUBLIC $<TARGET_PROPERTY:Kestrel::plugin,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(kestrel_waypoint_sampler_core PUBLIC Eigen3::Eigen)
kestrel_warnings(kestrel_waypoint_sampler_core)

kestrel_add_plugin(waypoint_sampler tracking SOURCES waypoint_sampler_plugin.cpp LIBS kestrel_waypoint_sampler_core)
# The slot's contract (framework/testing): the test conformance_tracking_waypoint_sampler.
kestrel_add_conformance_test(waypoint_sampler tracking)

kestrel_add_gtest(waypoint_sampler_test SOURCES test/waypoint_sampler_test.cpp LIBS kestrel_waypoint_sampler_core)
# The plugin as the executive sees it: loaded through the framework's loader, configured with its
# schema's defaults.
kestrel_add_gtest(waypoint_sampler_plugin_test SOURCES test/waypoint_sampler_plugin_test.cpp
  LIBS Kestrel::framework)
if(TARGET waypoint_sampler_plugin_test)
  add_dependencies(waypoint_sampler_plugin_test kestrel_tracking_waypoint_sampler)
endif()

if(KESTREL_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_waypoint_sampler bench/bench_waypoint_sampler.cpp)
    target_link_libraries(bench_waypoint_sampler PRIVATE kestrel_waypoint_sampler_core benchmark::benchmark)
    set_target_properties(bench_waypoint_sampler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(bench_waypoint_sampler)
  endif()
endif()
