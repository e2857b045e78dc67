# Kestrel::testing (issue 28): the per-slot plugin conformance suite, installed
# with the framework so that out-of-tree plugins run it too, and its GoogleTest
# runner kestrel-conformance (kestrel_add_conformance_test in CMake). The
# header-only helpers beside it (recording_context.hpp, load_plugin.hpp) need
# no library.
add_library(kestrel_testing SHARED
  src/conformance_subject.cpp
  src/conformance_args.cpp
  src/conformance_cases.cpp
  src/cases_plugin.cpp
  src/cases_planning.cpp
  src/cases_odometry.cpp
  src/cases_mapping.cpp
  src/cases_estimation.cpp
  src/cases_tracking.cpp
  src/cases_control.cpp
  src/scenes.cpp
  src/isolated_case.cpp
)
add_library(Kestrel::testing ALIAS kestrel_testing)
# The config reader's own validation (framework/src/config_validate.hpp) admits the suite's values.
target_include_directories(kestrel_testing PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
target_link_libraries(kestrel_testing PUBLIC Kestrel::framework PRIVATE yaml-cpp Threads::Threads)
set_target_properties(kestrel_testing PROPERTIES CXX_VISIBILITY_PRESET default VISIBILITY_INLINES_HIDDEN OFF
  EXPORT_NAME testing OUTPUT_NAME kestrel_testing INSTALL_RPATH "$ORIGIN")
kestrel_warnings(kestrel_testing)

if(NOT TARGET GTest::gtest)
  find_package(GTest QUIET)
endif()
if(TARGET GTest::gtest)
  add_executable(kestrel_conformance runner/conformance_main.cpp)
  add_executable(Kestrel::conformance ALIAS kestrel_conformance)
  target_link_libraries(kestrel_conformance PRIVATE kestrel_testing GTest::gtest Threads::Threads)
  set_target_properties(kestrel_conformance PROPERTIES OUTPUT_NAME kestrel-conformance EXPORT_NAME conformance
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  kestrel_warnings(kestrel_conformance)
endif()
