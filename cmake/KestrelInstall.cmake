# cmake --install: headers, libkestrel_plugin, libkestrel_obstacle_grid, libkestrel_framework, plugins, the kestrel command and
# a KestrelConfig.cmake so that out-of-tree plugins use find_package(Kestrel).
include(CMakePackageConfigHelpers)
# Components: dev (headers, library, CMake package), runtime (the kestrel command), plugins (the rest).
install(TARGETS kestrel_plugin kestrel_obstacle_grid kestrel_framework EXPORT KestrelTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The conformance suite and its runner (framework/testing), for out-of-tree plugins' tests.
install(TARGETS kestrel_testing EXPORT KestrelTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
if(TARGET kestrel_conformance)
  install(TARGETS kestrel_conformance EXPORT KestrelTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT dev)
endif()
# One include/kestrel: what a plugin needs, the obstacle grid, the executive.
foreach(_dir plugin/include obstacle_grid/include include)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/framework/${_dir}/kestrel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
endforeach()
install(EXPORT KestrelTargets NAMESPACE Kestrel:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Kestrel COMPONENT dev)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/KestrelConfig.cmake.in
  ${CMAKE_BINARY_DIR}/KestrelConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Kestrel)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/KestrelConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/KestrelConfig.cmake ${CMAKE_BINARY_DIR}/KestrelConfigVersion.cmake
  ${CMAKE_SOURCE_DIR}/cmake/KestrelPluginFunctions.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Kestrel COMPONENT dev)
