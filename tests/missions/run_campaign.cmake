# Shared by the campaign checks of tests/missions: flies CONFIG for SEEDS
# seeds into ${WORK} with `kestrel campaign` and sets `rows` (campaign.csv
# without its header: world,kind,seed,success,failure,collisions,...) and `n`.
macro(kestrel_run_campaign config seeds)
  file(REMOVE_RECURSE ${WORK})
  execute_process(COMMAND ${KESTREL} campaign ${config} --seeds ${seeds} --jobs 2
    --out ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kestrel campaign failed (${rc}):\n${err}")
  endif()
  file(STRINGS ${WORK}/campaign.csv rows)
  list(REMOVE_AT rows 0)  # the header
  list(LENGTH rows n)
endmacro()
