# The MAVLink link to an autopilot (issue 25): the codec (frames, checksums,
# the common messages Kestrel speaks), the link (UDP, serial), the autopilot
# side (handshake, telemetry, clock sync, climb-rate-to-thrust) and the
# `mavlink` hardware plugin that flies PX4 offboard / ArduPilot guided.
add_library(kestrel_mavlink_codec STATIC codec/crc.cpp codec/messages.cpp codec/frame.cpp)
target_include_directories(kestrel_mavlink_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec)
set_target_properties(kestrel_mavlink_codec PROPERTIES POSITION_INDEPENDENT_CODE ON)
kestrel_warnings(kestrel_mavlink_codec)
kestrel_add_gtest(mavlink_codec_test SOURCES test/test_codec.cpp LIBS kestrel_mavlink_codec)

add_library(kestrel_mavlink_autopilot STATIC link/link.cpp autopilot/dialect.cpp autopilot/handshake.cpp
  autopilot/telemetry.cpp)
target_include_directories(kestrel_mavlink_autopilot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(kestrel_mavlink_autopilot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/autopilot)
target_link_libraries(kestrel_mavlink_autopilot PUBLIC kestrel_mavlink_codec Kestrel::plugin)
set_target_properties(kestrel_mavlink_autopilot PROPERTIES POSITION_INDEPENDENT_CODE ON)
kestrel_warnings(kestrel_mavlink_autopilot)

kestrel_add_plugin(mavlink hardware SOURCES mavlink_plugin.cpp LIBS kestrel_mavlink_autopilot)
kestrel_add_gtest(mavlink_autopilot_test SOURCES test/test_autopilot.cpp LIBS kestrel_mavlink_autopilot)
# The serial link on a pseudo-terminal pair (openpty, in libutil).
kestrel_add_gtest(mavlink_serial_link_test SOURCES test/test_serial_link.cpp LIBS kestrel_mavlink_autopilot util)

# The independent check: node-mavlink (tests/js) decodes what the codec
# writes, and the codec decodes what node-mavlink writes.
if(KESTREL_BUILD_TESTS)
  add_executable(mavlink_probe test/mavlink_probe.cpp)
  target_link_libraries(mavlink_probe PRIVATE kestrel_mavlink_codec)
  kestrel_warnings(mavlink_probe)
  find_program(KESTREL_NODE node)
  if(KESTREL_NODE)
    add_test(NAME mavlink_codec_js COMMAND ${KESTREL_NODE} --test ${CMAKE_SOURCE_DIR}/tests/js/mavlink_codec.test.js
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/js)
    set_tests_properties(mavlink_codec_js PROPERTIES ENVIRONMENT "MAVLINK_PROBE=$<TARGET_FILE:mavlink_probe>")
    kestrel_test_timeout(mavlink_codec_js 120)
    # The closed loop: `kestrel run --realtime` flies node-mavlink's PX4
    # stand-in (tests/js/px4_standin.js) over loopback UDP.
    add_test(NAME mavlink_autopilot_js COMMAND ${KESTREL_NODE} --test ${CMAKE_SOURCE_DIR}/tests/js/mavlink_autopilot.test.js
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/js)
    set_tests_properties(mavlink_autopilot_js PROPERTIES ENVIRONMENT
      "KESTREL=$<TARGET_FILE:kestrel>;KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR};KESTREL_TEST_PLUGIN_DIR=${KESTREL_TEST_PLUGIN_DIR}")
    kestrel_test_timeout(mavlink_autopilot_js 400)
    # The same against ArduPilot Copter's rules (tests/js/ardupilot_standin.js).
    add_test(NAME mavlink_ardupilot_js COMMAND ${KESTREL_NODE} --test ${CMAKE_SOURCE_DIR}/tests/js/mavlink_ardupilot.test.js
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/js)
    set_tests_properties(mavlink_ardupilot_js PROPERTIES ENVIRONMENT
      "KESTREL=$<TARGET_FILE:kestrel>;KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR};KESTREL_TEST_PLUGIN_DIR=${KESTREL_TEST_PLUGIN_DIR}")
    kestrel_test_timeout(mavlink_ardupilot_js 300)
  endif()
endif()

# The hardware slot's conformance cases (issue 28) on an ephemeral port: no
# autopilot is needed to configure, activate or report.
kestrel_add_conformance_test(mavlink hardware PARAMS connection=udp://127.0.0.1:0)
