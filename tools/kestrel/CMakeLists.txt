# What the offline commands share with the tests that check them: plugin
# parameters, the offline Context, two scans registered with any plugin; the
# compare's statistics and OMPL's benchmark log format.
add_library(kestrel_offline STATIC offline_support.cpp scan_pair.cpp compare_stats.cpp ompl_benchmark_log.cpp)
target_include_directories(kestrel_offline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_offline PUBLIC Kestrel::framework PRIVATE yaml-cpp)
target_compile_definitions(kestrel_offline PRIVATE KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  KESTREL_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/kestrel")
kestrel_warnings(kestrel_offline)

add_executable(kestrel
  main.cpp
  cmd_register.cpp
  cmd_run.cpp
  run_telemetry.cpp
  cmd_validate.cpp
  cmd_plugins.cpp
  cmd_plugins_check.cpp
  cmd_docs.cpp
  cmd_report.cpp
  cmd_compare.cpp
  cmd_compare_slot.cpp
  compare_flights.cpp
  compare_slot.cpp
  compare_maps.cpp
  compare_runner.cpp
  compare_statistics.cpp
  compare_ompl_log.cpp
  cmd_campaign.cpp
  campaign_config.cpp
  campaign_runs.cpp
  campaign_results.cpp
  schema_json.cpp
  cmd_odometry.cpp
  cmd_eval_poses.cpp
  cmd_export_sequence.cpp
  cmd_map.cpp
  map_poses.cpp
  map_writers.cpp
  offline_progress.cpp
  scan_input.cpp
  folder_feed.cpp
  pcap_feed.cpp
  recording_feed.cpp
  export_feed.cpp
)
target_link_libraries(kestrel PRIVATE kestrel_offline Kestrel::framework Kestrel::testing kestrel_telemetry kestrel_sim
  kestrel_scanio kestrel_recordings yaml-cpp)
# --pcap FILE --metadata FILE: the Ouster input (plugins/hardware/ouster, built when libpcap is found).
if(TARGET kestrel_ouster)
  target_link_libraries(kestrel PRIVATE kestrel_ouster)
  target_compile_definitions(kestrel PRIVATE KESTREL_WITH_OUSTER=1)
endif()
target_compile_definitions(kestrel PRIVATE KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" KESTREL_VERSION="${PROJECT_VERSION}"
  KESTREL_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/kestrel")
install(PROGRAMS ${CMAKE_SOURCE_DIR}/tools/report/kestrel_report.py ${CMAKE_SOURCE_DIR}/tools/report/compare_plots.py
  ${CMAKE_SOURCE_DIR}/tools/report/plot_trajectories.py DESTINATION ${CMAKE_INSTALL_DATADIR}/kestrel COMPONENT runtime)
kestrel_warnings(kestrel)
set_target_properties(kestrel PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS kestrel RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# docs/configuration.md must equal what the schemas generate.
if(KESTREL_BUILD_TESTS)
  add_test(NAME framework_configuration_doc_matches_schemas
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DDOC=${CMAKE_SOURCE_DIR}/docs/configuration.md
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_config_doc.cmake)
endif()

# Every mission, variant and fault config in configs/ validates.
if(KESTREL_BUILD_TESTS)
  add_test(NAME framework_shipped_configs_validate
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DSOURCE=${CMAKE_SOURCE_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_configs_validate.cmake)
  set_tests_properties(framework_shipped_configs_validate PROPERTIES
    ENVIRONMENT "KESTREL_PLUGIN_PATH=${KESTREL_PLUGIN_OUTPUT_DIR}")
endif()

# `kestrel COMMAND --help` prints that command's usage and succeeds.
if(KESTREL_BUILD_TESTS)
  add_test(NAME framework_cli_command_help COMMAND kestrel compare --help)
  set_tests_properties(framework_cli_command_help PROPERTIES PASS_REGULAR_EXPRESSION "compare CONFIG --out DIR")
  add_test(NAME framework_cli_campaign_help COMMAND kestrel campaign -h)
  set_tests_properties(framework_cli_campaign_help PROPERTIES PASS_REGULAR_EXPRESSION "campaign --merge DIR")
endif()

# kestrel run writes a report (plots and HTML) next to the recording.
if(KESTREL_BUILD_TESTS)
  add_test(NAME framework_run_writes_report
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DPLUGINS=${KESTREL_TEST_PLUGIN_DIR}
      -DSOURCE=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/tests/report_run -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report.cmake)
endif()

# kestrel campaign: config errors, sharding and merging (flies two short runs).
if(KESTREL_BUILD_TESTS AND TARGET kestrel_planning_lattice AND TARGET kestrel_mapping_voxel_window)
  add_test(NAME framework_campaign_shards_merge
    COMMAND ${CMAKE_COMMAND} -DKESTREL=$<TARGET_FILE:kestrel> -DSOURCE=${CMAKE_SOURCE_DIR}
      -DWORK=${CMAKE_BINARY_DIR}/tests/campaign -P ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign.cmake)
  kestrel_test_timeout(framework_campaign_shards_merge 900)
endif()
