# libkestrel_telemetry: the operator console (Foxglove WebSocket server) and the
# MCAP flight log (issue 9). Linked by the kestrel tool, not by plugins.
find_package(Boost 1.70 REQUIRED)  # header-only asio, for websocketpp
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
find_path(LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
find_package(ZLIB REQUIRED)  # its CRC-32 for MCAP records

# What clients send, parsed without a socket: its own library so that the
# fuzz build (tests/fuzz) needs neither websocketpp nor MCAP.
add_library(kestrel_client_protocol STATIC src/client_messages.cpp src/operator_input.cpp)
target_include_directories(kestrel_client_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kestrel_client_protocol PUBLIC Kestrel::framework nlohmann_json::nlohmann_json)
kestrel_warnings(kestrel_client_protocol)

add_library(kestrel_telemetry STATIC
  src/channels.cpp
  src/flight_encoder.cpp
  src/async_observer.cpp
  src/mcap_writer.cpp
  src/mcap_recorder.cpp
  src/foxglove_server.cpp
  src/live_console.cpp
)
target_include_directories(kestrel_telemetry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(kestrel_telemetry SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${Boost_INCLUDE_DIRS}
  ${ZSTD_INCLUDE_DIR} ${LZ4_INCLUDE_DIR})
target_link_libraries(kestrel_telemetry PUBLIC Kestrel::framework kestrel_client_protocol PRIVATE ${ZSTD_LIBRARY} ${LZ4_LIBRARY} ZLIB::ZLIB Threads::Threads)
kestrel_warnings(kestrel_telemetry)

if(KESTREL_BUILD_TESTS)
  kestrel_add_gtest(telemetry_test SOURCES test/operator_input_test.cpp test/client_messages_test.cpp test/base64_crc_test.cpp test/encoder_test.cpp
    LIBS kestrel_telemetry)
endif()

# The console and the MCAP log, tested with Foxglove's own JavaScript clients
# (tests/js, `npm ci` by tools/setup.sh). They fly short simulated missions
# with the sim and the paper pipeline's plugins.
if(KESTREL_BUILD_TESTS)
  find_program(KESTREL_NODE node)
  if(KESTREL_NODE)
    foreach(_t live_console stalled_client mcap_log)
      add_test(NAME telemetry_js_${_t} COMMAND ${KESTREL_NODE} --test ${CMAKE_SOURCE_DIR}/tests/js/${_t}.test.js
        WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/js)
      set_tests_properties(telemetry_js_${_t} PROPERTIES
        ENVIRONMENT "KESTREL=$<TARGET_FILE:kestrel>;KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
      kestrel_test_timeout(telemetry_js_${_t} 300)
    endforeach()
  else()
    message(STATUS "node not found: the JavaScript operator-console tests are not registered (tools/setup.sh installs nodejs)")
  endif()
endif()
