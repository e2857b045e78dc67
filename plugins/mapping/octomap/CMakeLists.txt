# plugins/mapping/octomap: the OctoMap baseline behind the mapping slot.
if(NOT KESTREL_WITH_OCTOMAP)
  return()
endif()
find_package(octomap QUIET)
if(NOT octomap_FOUND)
  message(STATUS "octomap not found: skipping the OctoMap mapping baseline")
  return()
endif()

# The algorithm core: no plugin machinery, tested directly.
add_library(kestrel_octomap_core STATIC src/octomap_mapper.cpp)
target_include_directories(kestrel_octomap_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_SOURCE_DIR}/framework/plugin/include)
target_include_directories(kestrel_octomap_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(kestrel_octomap_core PUBLIC Eigen3::Eigen PRIVATE ${OCTOMAP_LIBRARIES})
kestrel_warnings(kestrel_octomap_core)

kestrel_add_plugin(octomap mapping SOURCES octomap_plugin.cpp LIBS kestrel_octomap_core Kestrel::obstacle_grid)
# The slot's contract (framework/testing): the test conformance_mapping_octomap.
kestrel_add_conformance_test(octomap mapping)

kestrel_add_gtest(octomap_test
  SOURCES test/octomap_test.cpp
  LIBS kestrel_octomap_core)
if(TARGET octomap_test)
  # The synthetic LiDAR scans live beside the voxel_window tests.
  target_include_directories(octomap_test PRIVATE ${CMAKE_SOURCE_DIR}/plugins/mapping/voxel_window/test)
endif()
