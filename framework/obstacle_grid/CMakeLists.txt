# libkestrel_obstacle_grid (Kestrel::obstacle_grid): the bucket-grid obstacle
# map (kestrel/obstacle_grid.hpp), for the plugins that build maps.
add_library(kestrel_obstacle_grid SHARED src/obstacle_map_grid.cpp)
add_library(Kestrel::obstacle_grid ALIAS kestrel_obstacle_grid)
target_include_directories(kestrel_obstacle_grid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kestrel_obstacle_grid PUBLIC Kestrel::plugin)
set_target_properties(kestrel_obstacle_grid PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF
  EXPORT_NAME obstacle_grid OUTPUT_NAME kestrel_obstacle_grid)
kestrel_warnings(kestrel_obstacle_grid)
