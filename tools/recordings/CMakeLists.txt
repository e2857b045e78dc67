# tools/recordings: recordings made with ROS as sensor input (a ROS 1 bag
# through librosbag, a ROS 2 MCAP file through our own reader and CDR
# decoder), for the offline commands and the replay plugin (which links it
# into its shared module: the project builds position-independent code).
set(_rec_sources sensor_source.cpp ordered_source.cpp point_cloud.cpp azimuth_times.cpp imu_message.cpp
  mcap_reader.cpp mcap_source.cpp cdr_reader.cpp ros2_messages.cpp)

# librosbag from Debian (librosbag-dev, libsensor-msgs-dev). Its CMake config
# goes through ament/catkin macros that need ROS's Python packages, so the
# headers and libraries are found one by one instead.
find_path(KESTREL_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(KESTREL_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/PointCloud2.h)
find_path(KESTREL_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(KESTREL_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(KESTREL_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(KESTREL_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_path(KESTREL_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
option(KESTREL_WITH_ROSBAG "Read ROS 1 bags through librosbag where it is found" ON)
set(_rosbag_libs "")
set(_rosbag_found ${KESTREL_WITH_ROSBAG})
foreach(_lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge)
  find_library(KESTREL_ROSBAG_LIB_${_lib} ${_lib})
  if(KESTREL_ROSBAG_LIB_${_lib})
    list(APPEND _rosbag_libs ${KESTREL_ROSBAG_LIB_${_lib}})
  else()
    set(_rosbag_found OFF)
  endif()
endforeach()
set(_rosbag_includes ${KESTREL_ROSBAG_INCLUDE_DIR} ${KESTREL_SENSOR_MSGS_INCLUDE_DIR} ${KESTREL_PLUGINLIB_INCLUDE_DIR}
  ${KESTREL_CLASS_LOADER_INCLUDE_DIR} ${KESTREL_RCPPUTILS_INCLUDE_DIR} ${KESTREL_RCUTILS_INCLUDE_DIR}
  ${KESTREL_AMENT_INDEX_INCLUDE_DIR})
foreach(_dir IN LISTS _rosbag_includes)
  if(NOT _dir)
    set(_rosbag_found OFF)
  endif()
endforeach()
set(KESTREL_HAVE_ROSBAG ${_rosbag_found} CACHE INTERNAL "librosbag found: ROS 1 bags are read")
if(_rosbag_found)
  list(APPEND _rec_sources ros1_bag_source.cpp)
else()
  message(STATUS "tools/recordings: librosbag-dev or libsensor-msgs-dev not found (or KESTREL_WITH_ROSBAG off): "
    "ROS 1 bags are not read (tools/setup.sh installs them); MCAP files are")
  list(APPEND _rec_sources ros1_bag_missing.cpp)
endif()

find_path(ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
find_package(ZLIB REQUIRED)

add_library(kestrel_recordings STATIC ${_rec_sources})
target_include_directories(kestrel_recordings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Only the MCAP framing constants of the telemetry library, not the library.
target_include_directories(kestrel_recordings PRIVATE ${PROJECT_SOURCE_DIR}/telemetry/include)
target_include_directories(kestrel_recordings SYSTEM PRIVATE ${ZSTD_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})
target_link_libraries(kestrel_recordings PUBLIC Kestrel::plugin PRIVATE ${ZSTD_LIBRARY} ${LZ4_LIBRARY} ZLIB::ZLIB)
if(_rosbag_found)
  target_include_directories(kestrel_recordings SYSTEM PRIVATE ${_rosbag_includes})
  target_link_libraries(kestrel_recordings PRIVATE ${_rosbag_libs})
endif()
kestrel_warnings(kestrel_recordings)

# Tests on recordings they write themselves: ROS 1 bags with librosbag's
# writer, MCAP files with @mcap/core (node, tests/js: `npm ci` by tools/setup.sh).
if(KESTREL_BUILD_TESTS)
  find_program(KESTREL_NODE node)
  if(NOT KESTREL_NODE)
    set(KESTREL_NODE node)  # the MCAP tests then fail, saying node is missing
  endif()
  set(_rec_test_helpers test/synthetic_recording.cpp)
  if(_rosbag_found)
    list(APPEND _rec_test_helpers test/synthetic_bag_writer.cpp)
  else()
    list(APPEND _rec_test_helpers test/synthetic_bag_missing.cpp)
  endif()
  add_library(kestrel_recordings_testing STATIC ${_rec_test_helpers})
  target_include_directories(kestrel_recordings_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test
    ${PROJECT_SOURCE_DIR}/tools/scanio/test)
  target_link_libraries(kestrel_recordings_testing PUBLIC kestrel_recordings PRIVATE kestrel_telemetry
    nlohmann_json::nlohmann_json)
  target_compile_definitions(kestrel_recordings_testing PRIVATE KESTREL_NODE="${KESTREL_NODE}"
    KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(_rosbag_found)
    target_include_directories(kestrel_recordings_testing SYSTEM PRIVATE ${_rosbag_includes})
    target_link_libraries(kestrel_recordings_testing PRIVATE ${_rosbag_libs})
    target_compile_definitions(kestrel_recordings_testing PUBLIC KESTREL_TEST_ROSBAG=1)
  endif()
  kestrel_warnings(kestrel_recordings_testing)

  kestrel_add_gtest(recordings_test SOURCES test/recordings_test.cpp LIBS kestrel_recordings_testing kestrel_telemetry)

  # The offline commands on recordings, through the CLI.
  if(TARGET kestrel)
    target_compile_definitions(recordings_test PRIVATE KESTREL_CLI="$<TARGET_FILE:kestrel>")
    kestrel_add_gtest(recordings_cli_test SOURCES test/recordings_cli_test.cpp
      LIBS kestrel_recordings_testing kestrel_odom_eval nlohmann_json::nlohmann_json)
    target_compile_definitions(recordings_cli_test PRIVATE KESTREL_CLI="$<TARGET_FILE:kestrel>")
    add_dependencies(recordings_cli_test kestrel)
    foreach(_plugin kestrel_odometry_mars kestrel_mapping_voxel_window)
      if(TARGET ${_plugin})
        add_dependencies(recordings_cli_test ${_plugin})
      endif()
    endforeach()
  else()
    target_compile_definitions(recordings_test PRIVATE KESTREL_CLI="kestrel")
  endif()
endif()
