# plugins/mapping/voxel_window: the paper's windowed voxel occupancy map (3.D).

# The algorithm core: no plugin machinery, tested directly.
add_library(kestrel_voxel_window_core STATIC src/voxel_window.cpp src/ray_tracer.cpp src/ray_tracer_avx512.cpp
  src/ray_tracer_inner_avx512.cpp src/point_binning_avx512.cpp)
# Header-only framework types (kestrel/types.hpp) only: the core does not link the framework.
target_include_directories(kestrel_voxel_window_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_SOURCE_DIR}/framework/plugin/include)
target_link_libraries(kestrel_voxel_window_core PUBLIC Eigen3::Eigen)
kestrel_warnings(kestrel_voxel_window_core)

kestrel_add_plugin(voxel_window mapping SOURCES voxel_window_plugin.cpp LIBS kestrel_voxel_window_core Kestrel::obstacle_grid)
# The slot's contract (framework/testing): the test conformance_mapping_voxel_window.
kestrel_add_conformance_test(voxel_window mapping)

# Synthetic LiDAR scans of box worlds, shared by the tests and bench_mapping.
add_library(kestrel_mapping_synthetic INTERFACE)
target_include_directories(kestrel_mapping_synthetic INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/test)

kestrel_add_gtest(voxel_window_test
  SOURCES test/voxel_window_test.cpp test/dda_test.cpp test/window_history_test.cpp test/ray_tracer_test.cpp
    test/reference_window_test.cpp test/slot_index_test.cpp test/walk_paths_test.cpp
  LIBS kestrel_voxel_window_core kestrel_mapping_synthetic)
if(TARGET voxel_window_test)
  # The ray walks are internal to the core (src/ray_tracer.hpp).
  target_include_directories(voxel_window_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()

kestrel_add_gtest(lazy_obstacle_map_test
  SOURCES test/lazy_obstacle_map_test.cpp
  LIBS kestrel_voxel_window_core Kestrel::framework)

# Agreement with the OctoMap baseline and the A/B benchmark need both cores.
if(TARGET kestrel_octomap_core)
  kestrel_add_gtest(mapping_agreement_test
    SOURCES test/agreement_test.cpp
    LIBS kestrel_voxel_window_core kestrel_octomap_core kestrel_mapping_synthetic)
endif()

# Both plugins through the framework's registry, as the executive loads them.
if(TARGET kestrel_mapping_octomap)
  kestrel_add_gtest(mapping_plugins_test
    SOURCES test/mapping_plugins_test.cpp
    LIBS Kestrel::framework kestrel_mapping_synthetic)
  if(TARGET mapping_plugins_test)
    add_dependencies(mapping_plugins_test kestrel_mapping_voxel_window kestrel_mapping_octomap)
  endif()
endif()

# The same on the paper's worlds, scanned by the simulator library.
if(TARGET kestrel_octomap_core AND TARGET kestrel_sim)
  kestrel_add_gtest(mapping_sim_worlds_test
    SOURCES test/sim_worlds_test.cpp
    LIBS kestrel_voxel_window_core kestrel_octomap_core kestrel_sim)
endif()

if(KESTREL_BUILD_BENCH AND TARGET kestrel_octomap_core)
  find_package(benchmark REQUIRED)
  add_executable(bench_mapping bench/bench_mapping.cpp)
  target_link_libraries(bench_mapping PRIVATE kestrel_voxel_window_core kestrel_octomap_core
    kestrel_mapping_synthetic Kestrel::framework benchmark::benchmark)
  set_target_properties(bench_mapping PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  if(TARGET kestrel_sim)
    target_link_libraries(bench_mapping PRIVATE kestrel_sim)
    target_compile_definitions(bench_mapping PRIVATE KESTREL_BENCH_WITH_SIM KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
  kestrel_warnings(bench_mapping)
endif()
