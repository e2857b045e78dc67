add_library(kestrel_replay_core STATIC recording_reader.cpp)
# Kestrel's own recordings are the executive's format (its recorder's
# scans.bin): the one plugin that links the executive, for its reader.
target_link_libraries(kestrel_replay_core PUBLIC Kestrel::framework)
# Recordings made with ROS (tools/recordings: ROS 1 bags, MCAP), apart from
# the flight-recording reader, which the fuzz build takes alone.
add_library(kestrel_replay_bag STATIC bag_replay.cpp)
target_link_libraries(kestrel_replay_bag PUBLIC Kestrel::plugin kestrel_recordings)
target_include_directories(kestrel_replay_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
kestrel_warnings(kestrel_replay_core)
kestrel_warnings(kestrel_replay_bag)
kestrel_add_plugin(replay hardware SOURCES replay_plugin.cpp LIBS kestrel_replay_core kestrel_replay_bag)
# The slot's contract (framework/testing): the test conformance_hardware_replay,
# on a recording of a short flight that a fixture makes first.
set(_replay_recording ${CMAKE_BINARY_DIR}/tests/replay_conformance)
kestrel_add_conformance_test(replay hardware PARAMS recording=${_replay_recording}/out)
if(TEST conformance_hardware_replay)
  add_test(NAME conformance_hardware_replay_recording
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DPLUGINS=${KESTREL_TEST_PLUGIN_DIR}
      -DWORK=${_replay_recording} -DHOP=${CMAKE_SOURCE_DIR}/tests/plugins/hop_pipeline.cmake
      -P ${CMAKE_CURRENT_SOURCE_DIR}/test/record_for_conformance.cmake)
  set_tests_properties(conformance_hardware_replay_recording PROPERTIES FIXTURES_SETUP replay_recording LABELS conformance)
  set_tests_properties(conformance_hardware_replay PROPERTIES FIXTURES_REQUIRED replay_recording)
endif()
kestrel_add_gtest(replay_test SOURCES test/replay_test.cpp test/replay_bag_test.cpp
  LIBS kestrel_replay_core kestrel_recordings_testing nlohmann_json::nlohmann_json)
if(TARGET replay_test)
  add_dependencies(replay_test kestrel kestrel_hardware_replay kestrel_hardware_testbed kestrel_odometry_truth_echo
    kestrel_mapping_point_map kestrel_estimation_passthrough kestrel_planning_straight_line kestrel_tracking_follow
    kestrel_control_pd)
  if(TARGET kestrel_odometry_mars)
    add_dependencies(replay_test kestrel_odometry_mars)
  endif()
  target_compile_definitions(replay_test PRIVATE KESTREL_TEST_PLUGIN_DIR="${KESTREL_TEST_PLUGIN_DIR}"
    KESTREL_CLI="$<TARGET_FILE:kestrel>")
endif()
