# libkestrel_plugin (Kestrel::plugin): what a plugin needs, and the only
# library kestrel_add_plugin links. Nothing here knows the executive: a plugin
# built against it carries no loop, recorder, config reader or SIMD kernel.
add_library(kestrel_plugin SHARED
  src/params.cpp
  src/slots.cpp
  src/enum_strings.cpp
  src/obstacle_map.cpp
  src/isolated_returns.cpp
  src/mixed_pixels.cpp
  src/thread_nice.cpp
)
add_library(Kestrel::plugin ALIAS kestrel_plugin)
target_include_directories(kestrel_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kestrel_plugin PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
set_target_properties(kestrel_plugin PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF
  EXPORT_NAME plugin OUTPUT_NAME kestrel_plugin)
kestrel_warnings(kestrel_plugin)
