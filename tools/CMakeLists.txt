# Scan and pose files for the offline commands.
add_subdirectory(scanio)
# The kestrel command line (it links every library: not part of the fuzz build).
if(NOT KESTREL_FUZZ)
  add_subdirectory(kestrel)
endif()
# Recordings made with ROS (ROS 1 bags, ROS 2 MCAP) as sensor input, for the
# kestrel command and the replay plugin.
add_subdirectory(recordings)
