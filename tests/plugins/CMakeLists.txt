# The framework's test plugins: small, honest plugins for testing the executive
# before (and independently of) the real ones. They live in their own folder,
# so `kestrel plugins` lists them only when a config's plugin_paths names it.
foreach(spec
    "testbed;hardware;testbed_hardware.cpp"
    "truth_echo;odometry;truth_echo_odometry.cpp"
    "point_map;mapping;point_map_mapping.cpp"
    "passthrough;estimation;passthrough_estimation.cpp"
    "straight_line;planning;straight_line_planning.cpp"
    "follow;tracking;follow_tracking.cpp"
    "pd;control;pd_control.cpp")
  list(GET spec 0 name)
  list(GET spec 1 slot)
  list(GET spec 2 src)
  kestrel_add_plugin(${name} ${slot} SOURCES ${src} NO_INSTALL)
  set_target_properties(kestrel_${slot}_${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KESTREL_TEST_PLUGIN_DIR})
  # Not installed: test plugins only.
endforeach()

# A planner that breaks the planning contract on purpose (careless_planning.cpp),
# in a folder of its own, and the test that the conformance suite fails it on
# exactly the points it breaks, through both of its front ends.
kestrel_add_plugin(careless planning SOURCES careless_planning.cpp NO_INSTALL)
set_target_properties(kestrel_planning_careless PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/contract_breakers)
if(TARGET kestrel_conformance AND TARGET kestrel)
  add_test(NAME conformance_fails_careless_planner
    COMMAND ${CMAKE_COMMAND} -DRUNNER=$<TARGET_FILE:kestrel_conformance> -DKESTREL=$<TARGET_FILE:kestrel>
      -DPLUGIN=$<TARGET_FILE:kestrel_planning_careless> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_careless_conformance.cmake)
  set_tests_properties(conformance_fails_careless_planner PROPERTIES LABELS conformance)
  kestrel_test_timeout(conformance_fails_careless_planner 600)
endif()

# The framework split (issue 24): plugins link libkestrel_plugin, not the executive.
if(CMAKE_READELF)
  add_test(NAME framework_plugins_link_the_sdk_only
    COMMAND ${CMAKE_COMMAND} -DREADELF=${CMAKE_READELF} -DPLUGIN_DIR=${KESTREL_PLUGIN_OUTPUT_DIR}
      -DSDK=$<TARGET_FILE:kestrel_plugin> -DEXECUTIVE_OK=replay -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_links.cmake)
endif()
