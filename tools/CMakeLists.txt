# Scan and pose files for the offline commands.
add_subdirectory(scanio)
# The kestrel command line (it links every library: not part of the fuzz build).
if(NOT KESTREL_FUZZ)
  add_subdirectory(kestrel)
endif()
