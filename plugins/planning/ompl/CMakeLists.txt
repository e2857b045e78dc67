# plugins/planning/ompl: OMPL baselines for the planning slot (geometric + kinodynamic).
if(NOT KESTREL_WITH_OMPL)
  return()
endif()
find_package(ompl QUIET)
if(NOT OMPL_FOUND)
  message(STATUS "planning/ompl: OMPL not found, skipping the OMPL baselines")
  return()
endif()

add_library(kestrel_ompl_core STATIC
  src/ompl_planner.cpp
  src/geometric.cpp
  src/kinodynamic.cpp
  src/time_parameterisation.cpp
  src/corner_blend.cpp
)
target_include_directories(kestrel_ompl_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  $<TARGET_PROPERTY:Kestrel::plugin,INTERFACE_INCLUDE_DIRECTORIES>)
target_include_directories(kestrel_ompl_core SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(kestrel_ompl_core PUBLIC ${OMPL_LIBRARIES} Eigen3::Eigen)
kestrel_warnings(kestrel_ompl_core)

kestrel_add_plugin(ompl planning SOURCES ompl_plugin.cpp LIBS kestrel_ompl_core)
# The slot's contract (framework/testing): the test conformance_planning_ompl.
kestrel_add_conformance_test(ompl planning)

set(_planning_test_support ${CMAKE_CURRENT_SOURCE_DIR}/../lattice/test)
kestrel_add_gtest(ompl_test SOURCES test/ompl_test.cpp test/corner_blend_test.cpp LIBS kestrel_ompl_core Kestrel::framework)
if(TARGET ompl_test)
  target_include_directories(ompl_test PRIVATE ${_planning_test_support})
endif()

# One suite over every planning plugin (both lattice variants and OMPL), loaded as plugins.
if(TARGET kestrel_planning_lattice)
  kestrel_add_gtest(planning_suite_test SOURCES test/planning_suite_test.cpp LIBS Kestrel::framework)
  if(TARGET planning_suite_test)
    target_include_directories(planning_suite_test PRIVATE ${_planning_test_support})
    add_dependencies(planning_suite_test kestrel_planning_lattice kestrel_planning_ompl)
  endif()
endif()

# bench_planning: the ICRA protocol, uniform vs multiresolution vs OMPL in one run.
if(KESTREL_BUILD_BENCH AND TARGET kestrel_lattice_core)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_planning bench/bench_planning.cpp)
    target_link_libraries(bench_planning PRIVATE kestrel_lattice_core kestrel_ompl_core Kestrel::framework benchmark::benchmark)
    target_include_directories(bench_planning PRIVATE ${_planning_test_support})
    set_target_properties(bench_planning PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    kestrel_warnings(bench_planning)
  endif()
endif()
