# The MAVLink link to an autopilot (issue 25). So far its codec: frames,
# checksums and the common messages Kestrel speaks; the hardware plugin that
# flies PX4 offboard / ArduPilot guided over it comes next.
add_library(kestrel_mavlink_codec STATIC codec/crc.cpp codec/messages.cpp codec/frame.cpp)
target_include_directories(kestrel_mavlink_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec)
set_target_properties(kestrel_mavlink_codec PROPERTIES POSITION_INDEPENDENT_CODE ON)
kestrel_warnings(kestrel_mavlink_codec)
kestrel_add_gtest(mavlink_codec_test SOURCES test/test_codec.cpp LIBS kestrel_mavlink_codec)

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
    set_tests_properties(mavlink_codec_js PROPERTIES TIMEOUT 120 ENVIRONMENT "MAVLINK_PROBE=$<TARGET_FILE:mavlink_probe>")
  endif()
endif()
