# Functions shared by the in-tree build and by out-of-tree plugins (installed with find_package(Kestrel)).

# kestrel_test_timeout(TEST SECONDS): the test's CTest timeout, five times
# longer in a sanitizer build (KESTREL_SANITIZE), where a flight runs 5-15
# times slower than in a release build (docs/sanitizers.md). A property set
# here wins over `ctest --timeout`, which only covers tests without one.
function(kestrel_test_timeout test seconds)
  if(KESTREL_SANITIZE)
    math(EXPR seconds "${seconds} * 5")
  endif()
  set_tests_properties(${test} PROPERTIES TIMEOUT ${seconds})
endfunction()

# kestrel_add_plugin(NAME SLOT SOURCES src... [LIBS lib...] [NO_INSTALL])
# Builds plugins/<slot>/<name> as a loadable module named kestrel_<slot>_<name>.so
# in the plugin folder; only the extern "C" descriptor is exported.
function(kestrel_add_plugin name slot)
  cmake_parse_arguments(KP "NO_INSTALL" "" "SOURCES;LIBS" ${ARGN})
  set(target kestrel_${slot}_${name})
  add_library(${target} MODULE ${KP_SOURCES})
  # What a plugin needs (framework/plugin), nothing of the executive: the
  # link refuses a symbol that is not in the plugin, Kestrel::plugin or LIBS,
  # so a plugin that reaches into the executive fails to build, not to load.
  target_link_libraries(${target} PRIVATE Kestrel::plugin ${KP_LIBS})
  if(NOT KESTREL_SANITIZE AND NOT KESTREL_FUZZ)  # sanitizer runtimes resolve their symbols at load time
    target_link_options(${target} PRIVATE LINKER:--no-undefined)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${KESTREL_PLUGIN_OUTPUT_DIR})
  target_compile_definitions(${target} PRIVATE KESTREL_PLUGIN_SLOT="${slot}" KESTREL_PLUGIN_NAME="${name}")
  if(COMMAND kestrel_warnings)
    kestrel_warnings(${target})
  endif()
  if(KESTREL_PLUGIN_INSTALL_DIR AND NOT KP_NO_INSTALL)
    # Installed plugins find libkestrel_framework two folders up (lib/kestrel/plugins -> lib),
    # or, out of the tree, in the Kestrel installation they were built against.
    set(rpath "$ORIGIN/../..")
    if(KESTREL_FRAMEWORK_LIBDIR)
      list(APPEND rpath ${KESTREL_FRAMEWORK_LIBDIR})
    endif()
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "${rpath}")
    install(TARGETS ${target} LIBRARY DESTINATION ${KESTREL_PLUGIN_INSTALL_DIR} COMPONENT plugins)
  endif()
endfunction()

# kestrel_add_gtest(NAME SOURCES src... [LIBS lib...])
# One GoogleTest executable; every TEST becomes its own ctest entry.
function(kestrel_add_gtest name)
  # ONE_PROCESS: one ctest entry for the whole binary instead of one per test
  # (a mission test's tests share one flight, which would otherwise be flown
  # again in every test's process).
  cmake_parse_arguments(KT "ONE_PROCESS" "" "SOURCES;LIBS" ${ARGN})
  if(NOT KESTREL_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${KT_SOURCES})
  target_link_libraries(${name} PRIVATE ${KT_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" KESTREL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    KESTREL_PLUGIN_DIR="${KESTREL_PLUGIN_OUTPUT_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(COMMAND kestrel_warnings)
    kestrel_warnings(${name})
  endif()
  if(KT_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
    return()
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    PROPERTIES ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
endfunction()

# kestrel_add_conformance_test(PLUGIN SLOT [WORLD file] [PARAMS key=yaml...] [QUICK])
# Runs the slot's conformance suite (kestrel/testing/conformance.hpp) on the
# plugin built here as the CTest test conformance_<slot>_<plugin>: one
# GoogleTest case per contract point, each failure naming its point. WORLD
# is what Context::world_file() returns (the simulator needs one), PARAMS are
# values for keys the plugin cannot run without (YAML, as in a config), QUICK
# leaves out the cases that read data files.
function(kestrel_add_conformance_test plugin slot)
  cmake_parse_arguments(KC "QUICK" "WORLD" "PARAMS" ${ARGN})
  if(NOT TARGET Kestrel::conformance)
    if(NOT KESTREL_FRAMEWORK_LIBDIR)  # in the tree: tests are off
      return()
    endif()
    message(FATAL_ERROR "kestrel_add_conformance_test: this Kestrel installation has no kestrel-conformance runner "
      "(it was built without GoogleTest)")
  endif()
  set(target kestrel_${slot}_${plugin})
  if(TARGET ${target})
    set(where $<TARGET_FILE:${target}>)  # exactly the library built here, not a copy elsewhere
  else()
    set(where ${KESTREL_PLUGIN_OUTPUT_DIR})
  endif()
  set(args --plugin ${plugin} --slot ${slot} --path ${where})
  if(KC_WORLD)
    list(APPEND args --world ${KC_WORLD})
  endif()
  foreach(p IN LISTS KC_PARAMS)
    list(APPEND args --param ${p})
  endforeach()
  if(KC_QUICK)
    list(APPEND args --quick)
  endif()
  if(KESTREL_REAL_LIDAR_DIR)
    list(APPEND args --real-lidar ${KESTREL_REAL_LIDAR_DIR})
  endif()
  add_test(NAME conformance_${slot}_${plugin} COMMAND Kestrel::conformance ${args})
  set_tests_properties(conformance_${slot}_${plugin} PROPERTIES LABELS conformance)
  kestrel_test_timeout(conformance_${slot}_${plugin} 900)
endfunction()
