# framework/ is two libraries and a helper (docs/writing-a-plugin.md, "What a plugin links"):
#   libkestrel_plugin          framework/plugin: what a plugin needs and all that every plugin
#                              links: the slot interfaces, types, params, the plugin ABI, the
#                              Context, trajectories, the obstacle map's interface, scan filters
#   libkestrel_obstacle_grid   framework/obstacle_grid: the bucket-grid obstacle map with its
#                              AVX-512 walk, for the plugins that build maps (and the executive)
#   libkestrel_framework       this folder: the executive: the loop, supervisor, missions,
#                              recorder, faults, config, the plugin loader
# as Nav2 keeps nav2_core (the interfaces) apart from its servers.
add_subdirectory(plugin)
add_subdirectory(obstacle_grid)

add_library(kestrel_framework SHARED
  src/loader.cpp
  src/suggest.cpp
  src/yaml_tree.cpp
  src/config.cpp
  src/framework_schemas.cpp
  src/compare_config.cpp
  src/recorder.cpp
  src/record.cpp
  src/recording_meta.cpp
  src/scan_record_reader.cpp
  src/supervisor.cpp
  src/command_response.cpp
  src/imu_bias_filter.cpp
  src/imu_response.cpp
  src/imu_drift.cpp
  src/blind_descent.cpp
  src/stop_signal.cpp
  src/trajectory_guard.cpp
  src/mission_runner.cpp
  src/flight_metrics.cpp
  src/map_truth.cpp
  src/landing_spot.cpp
  src/goal_relaxation.cpp
  src/loop_watchdog.cpp
  src/pipeline.cpp
  src/fault_injection.cpp
  src/flight_guard.cpp
  src/flight_goal.cpp
  src/flight_mode.cpp
  src/flight_loop.cpp
  src/flight_loop_modes.cpp
  src/flight_loop_fc.cpp
  src/slot_worker.cpp
  src/flight_operator.cpp
  src/executive.cpp
)
add_library(Kestrel::framework ALIAS kestrel_framework)
target_include_directories(kestrel_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kestrel_framework PUBLIC Kestrel::plugin Kestrel::obstacle_grid Eigen3::Eigen
  nlohmann_json::nlohmann_json PRIVATE yaml-cpp Threads::Threads ${CMAKE_DL_LIBS})
# The framework's API is exported; its internals stay hidden like a plugin's.
set_target_properties(kestrel_framework PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF EXPORT_NAME framework
  OUTPUT_NAME kestrel_framework)
kestrel_warnings(kestrel_framework)
# The compiled-in install folder of plugins (searched last).
target_compile_definitions(kestrel_framework PRIVATE
  KESTREL_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${KESTREL_PLUGIN_INSTALL_DIR}")

# Header sizes against file sizes for PCL's readers (scan files in
# tools/scanio): a library of its own so that scanio needs nothing of the
# framework's but headers.
add_library(kestrel_declared_size STATIC src/declared_size.cpp)
target_include_directories(kestrel_declared_size PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plugin/include>)
kestrel_warnings(kestrel_declared_size)
add_subdirectory(testing)

# Sanitizer builds keep plugins mapped after dlclose, so that LeakSanitizer
# can name the libraries whose memory is still held at exit (loader.cpp).
if(KESTREL_SANITIZE)
  set_source_files_properties(src/loader.cpp PROPERTIES COMPILE_DEFINITIONS KESTREL_KEEP_PLUGINS_MAPPED=1)
endif()
