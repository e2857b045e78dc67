# Scan and pose files for the offline commands.
add_subdirectory(scanio)
# The kestrel command line.
add_subdirectory(kestrel)
