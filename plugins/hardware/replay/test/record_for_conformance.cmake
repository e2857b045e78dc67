# Records a short flight of the framework's test plugins into WORK/out, the
# recording the replay's conformance suite plays (a CTest fixture: the replay
# cannot be configured without one).  -DKESTREL -DPLUGINS -DWORK -DHOP
include(${HOP})
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
kestrel_write_hop_pipeline(${WORK}/hop.yaml "${PLUGINS}" "{plugin: pd}")
execute_process(COMMAND ${KESTREL} run ${WORK}/hop.yaml --quiet --no-report --out ${WORK}/out
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/out/flight.jsonl)
  message(FATAL_ERROR "recording a flight for the replay's conformance suite failed (${rc}):\n${out}\n${err}")
endif()
