# Every pipeline the repository ships validates against the plugins' schemas:
# the missions, their variants and the fault scenarios (campaign and compare
# files have their own readers and tests).
file(GLOB configs ${SOURCE}/configs/*.yaml ${SOURCE}/configs/variants/*.yaml ${SOURCE}/configs/faults/*.yaml)
list(REMOVE_ITEM configs ${SOURCE}/configs/paper_pipeline.yaml)  # a fragment the missions include: no mission of its own
set(bad "")
foreach(c IN LISTS configs)
  execute_process(COMMAND ${KESTREL} validate ${c} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(APPEND bad "${c}:\n${out}${err}\n")
  endif()
endforeach()
list(LENGTH configs n)
if(NOT bad STREQUAL "")
  message(FATAL_ERROR "configs that do not validate:\n${bad}")
endif()
message("${n} configs validate")
