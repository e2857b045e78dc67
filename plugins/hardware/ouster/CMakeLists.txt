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
target_link_libraries(kestrel_ouster PUBLIC Kestrel::framework PRIVATE ${KESTREL_PCAP_LIBRARY})
kestrel_warnings(kestrel_ouster)
kestrel_add_plugin(ouster hardware SOURCES ouster_plugin.cpp LIBS kestrel_ouster)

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
  test/test_sweeps.cpp test/test_pcap.cpp LIBS kestrel_ouster kestrel_ouster_testsupport)
if(TARGET ouster_test)
  add_dependencies(ouster_test kestrel_hardware_ouster)
endif()
