# The out-of-tree path, end to end (issue 28): installs Kestrel's development
# files and command into a temporary prefix, builds the example plugin
# (examples/out_of_tree_plugin) against it with find_package(Kestrel), runs
# its conformance suite (its own CTest, kestrel_add_conformance_test), installs
# it into a prefix of its own, checks it with the installed `kestrel plugins
# --check`, and flies a short mission with it found on plugin_paths.
#   -DSOURCE_DIR -DBINARY_DIR -DWORK_DIR -DCTEST=ctest -DTEST_PLUGINS=<the framework's test plugins>
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(oot_prefix ${WORK_DIR}/oot_prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

foreach(comp dev runtime)
  run("cmake --install (component ${comp})" ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix} --component ${comp})
endforeach()
run("configuring the out-of-tree plugin" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/out_of_tree_plugin -B ${WORK_DIR}/build
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=${oot_prefix})
run("building the out-of-tree plugin" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)

# Its conformance suite, as its author runs it.
run("the out-of-tree plugin's own ctest (its conformance suite)" ${CTEST} --test-dir ${WORK_DIR}/build --output-on-failure)
if(NOT out MATCHES "conformance_control_level_hover" OR NOT out MATCHES "100% tests passed")
  message(FATAL_ERROR "the out-of-tree plugin's ctest did not run and pass conformance_control_level_hover:\n${out}")
endif()

# The install rule: into the plugin project's own prefix, where plugin_paths finds it.
run("installing the out-of-tree plugin" ${CMAKE_COMMAND} --install ${WORK_DIR}/build)
set(installed ${oot_prefix}/lib/kestrel/plugins/libkestrel_control_level_hover.so)
if(NOT EXISTS ${installed})
  file(GLOB_RECURSE got ${oot_prefix}/*)
  message(FATAL_ERROR "cmake --install put no ${installed}; it installed: ${got}")
endif()

# The installed kestrel lists it with its schema...
run("kestrel plugins --json" ${prefix}/bin/kestrel plugins --json --path ${oot_prefix}/lib/kestrel/plugins)
string(JSON n LENGTH "${out}")
set(found FALSE)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${out}" ${i} name)
  string(JSON slot GET "${out}" ${i} slot)
  string(JSON lib GET "${out}" ${i} library)
  if(name STREQUAL "level_hover" AND slot STREQUAL "control" AND lib STREQUAL installed)
    string(JSON kp GET "${out}" ${i} params 0 name)
    if(kp STREQUAL "kp")
      set(found TRUE)
    endif()
  endif()
endforeach()
if(NOT found)
  message(FATAL_ERROR "the installed kestrel did not list control/level_hover at ${installed} with its schema:\n${out}")
endif()
# ... and passes its contract points, a line each.
run("kestrel plugins --check level_hover" ${prefix}/bin/kestrel plugins --check level_hover --path ${oot_prefix}/lib/kestrel/plugins)
string(REGEX MATCHALL "\n  pass +control\\.[a-z_.]+" points "${out}")
list(LENGTH points n_points)
if(n_points LESS 3)
  message(FATAL_ERROR "kestrel plugins --check level_hover printed ${n_points} passing control points:\n${out}")
endif()

# A short flight with it as the controller, found on plugin_paths.
file(MAKE_DIRECTORY ${WORK_DIR}/flight)
include(${SOURCE_DIR}/tests/plugins/hop_pipeline.cmake)
kestrel_write_hop_pipeline(${WORK_DIR}/flight/hop.yaml "${oot_prefix}/lib/kestrel/plugins, ${TEST_PLUGINS}"
  "{plugin: level_hover, params: {kp: 1.2}}")
run("flying with the installed plugin" ${prefix}/bin/kestrel run ${WORK_DIR}/flight/hop.yaml --quiet --no-report
  --out ${WORK_DIR}/flight/out)
file(READ ${WORK_DIR}/flight/out/summary.json summary)
string(JSON success GET "${summary}" success)
if(NOT success)
  message(FATAL_ERROR "the flight with control/level_hover did not succeed:\n${summary}")
endif()
message(STATUS "out-of-tree control/level_hover: built against the installed Kestrel, ${n_points} control points "
  "pass, installed into its own prefix and flown")
