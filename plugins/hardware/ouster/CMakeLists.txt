# plugins/hardware/ouster: an Ouster OS-series LiDAR and its IMU (issue 26).
#   kestrel_ouster  the sensor's packets, metadata, range-to-XYZ, sweep
#                   assembly, pcap captures (libpcap) and the live UDP stream,
#                   behind OusterSource; also linked by the kestrel CLI
#                   (--pcap) and usable from another hardware plugin
#   ouster          the hardware plugin wrapping one OusterSource
find_library(KESTREL_PCAP_LIBRARY pcap)
find_path(KESTREL_PCAP_INCLUDE pcap/pcap.h)
if(NOT KESTREL_PCAP_LIBRARY OR NOT KESTREL_PCAP_INCLUDE)
  message(STATUS "plugins/hardware/ouster skipped: libpcap not found (apt-get install libpcap-dev)")
  return()
endif()

add_library(kestrel_ouster STATIC metadata.cpp lidar_packet.cpp imu_packet.cpp beam_projection.cpp
  sensor_clock.cpp sweep_assembler.cpp ipv4_reassembly.cpp pcap_reader.cpp udp_receiver.cpp ouster_source.cpp)
target_include_directories(kestrel_ouster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(kestrel_ouster SYSTEM PRIVATE ${KESTREL_PCAP_INCLUDE})
target_link_libraries(kestrel_ouster PUBLIC Kestrel::plugin PRIVATE ${KESTREL_PCAP_LIBRARY})
kestrel_warnings(kestrel_ouster)
kestrel_add_plugin(ouster hardware SOURCES ouster_plugin.cpp LIBS kestrel_ouster)
# The hardware slot's conformance cases (issue 28), on a 16-beam sensor's metadata and
# ports no other test listens on.
kestrel_add_conformance_test(ouster hardware PARAMS metadata=${CMAKE_CURRENT_SOURCE_DIR}/test/conformance_metadata.json
  lidar_port=27502 imu_port=27503)

if(NOT KESTREL_BUILD_TESTS)
  return()
endif()
# Packets, metadata and captures written from the documented layout (not by
# the decoder), and a sensor flown through a box world.
add_library(kestrel_ouster_testsupport STATIC test/packet_writer.cpp test/synthetic_ouster.cpp test/pcap_writer.cpp)
target_include_directories(kestrel_ouster_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
target_include_directories(kestrel_ouster_testsupport SYSTEM PRIVATE ${KESTREL_PCAP_INCLUDE})
target_link_libraries(kestrel_ouster_testsupport PUBLIC Kestrel::framework PRIVATE ${KESTREL_PCAP_LIBRARY})
kestrel_warnings(kestrel_ouster_testsupport)

kestrel_add_gtest(ouster_test SOURCES test/test_packets.cpp test/test_metadata.cpp test/test_projection.cpp
  test/test_sweeps.cpp test/test_pcap.cpp test/test_udp.cpp LIBS kestrel_ouster kestrel_ouster_testsupport)
if(TARGET ouster_test)
  add_dependencies(ouster_test kestrel_hardware_ouster)
endif()

# kestrel odometry / map / export-sequence --pcap through the CLI, on a
# capture of a sensor flown through the odometry tests' box world: those
# targets are defined after this folder, so the test is declared at the end
# of the top-level CMakeLists.
function(kestrel_ouster_cli_test)
  set(dir ${KESTREL_OUSTER_DIR})
  if(TARGET kestrel)  # issue 26's "kestrel plugins lists ouster", as the user runs it
    add_test(NAME ouster_listed_by_kestrel_plugins COMMAND kestrel plugins)
    set_tests_properties(ouster_listed_by_kestrel_plugins PROPERTIES
      ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}"
      PASS_REGULAR_EXPRESSION "\n  ouster +1\\.0\\.0 +An Ouster LiDAR")
  endif()
  if(NOT TARGET kestrel OR NOT TARGET kestrel_odom_synth OR NOT TARGET kestrel_odometry_mars)
    message(STATUS "ouster_cli_test skipped: needs the kestrel CLI and the mars odometry")
    return()
  endif()
  kestrel_add_gtest(ouster_cli_test SOURCES ${dir}/test/test_cli.cpp
    LIBS kestrel_ouster_testsupport kestrel_odom_synth kestrel_scanio kestrel_odom_eval)
  target_include_directories(ouster_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/scanio/test)
  target_compile_definitions(ouster_cli_test PRIVATE KESTREL_CLI="$<TARGET_FILE:kestrel>")
  add_dependencies(ouster_cli_test kestrel kestrel_odometry_mars)
  foreach(_p kestrel_mapping_voxel_window)
    if(TARGET ${_p})
      add_dependencies(ouster_cli_test ${_p})
    endif()
  endforeach()
endfunction()
# (A deferred call expands its arguments late: the folder goes through the cache.)
set(KESTREL_OUSTER_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "plugins/hardware/ouster")
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL kestrel_ouster_cli_test)
