# The conformance suite's two front ends (kestrel-conformance and `kestrel
# plugins --check`) on the deliberately careless planner
# (careless_planning.cpp): exactly the contract points it breaks fail, and
# every failure names its point.
#   cmake -DRUNNER=kestrel-conformance -DKESTREL=kestrel -DPLUGIN=libkestrel_planning_careless.so -P this
set(expected
  plugin.descriptor.valid
  plugin.report.json
  planning.goal_in_obstacle.returns_status
  planning.goal_outside_bounds.returns_status
  planning.nan_request.returns_status
  planning.time_budget.within_1_5x
  planning.fixed_charge.deterministic
  planning.trajectory.keeps_d_min)
list(SORT expected)

# The contract points named in `text` by lines matching `line` (a regex
# ending in the point), with `head` (a regex) taken off each.
function(points_in var text line head)
  string(REGEX MATCHALL "${line}" lines "${text}")
  set(got "")
  foreach(l IN LISTS lines)
    string(REGEX REPLACE "${head}" "" p "${l}")
    list(APPEND got ${p})
  endforeach()
  set(${var} "${got}" PARENT_SCOPE)
endfunction()

function(require_same what got)
  list(SORT got)
  if(NOT got STREQUAL expected)
    message(FATAL_ERROR "${what}: the failing contract points are\n  ${got}\nnot\n  ${expected}\n${ARGN}")
  endif()
endfunction()

# The GoogleTest runner: one test per point, "[  FAILED  ] careless.<point> (N ms)".
execute_process(COMMAND ${RUNNER} --plugin careless --slot planning --path ${PLUGIN}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "kestrel-conformance passed the careless planner:\n${out}")
endif()
points_in(failed "${out}" "\\[  FAILED  \\] careless\\.[a-z0-9_.]+ \\(" "^\\[  FAILED  \\] careless\\.| \\($")
require_same("kestrel-conformance" "${failed}" "${out}")
foreach(p IN LISTS expected)
  string(FIND "${out}" "contract point ${p} broken" at)
  if(at LESS 0)
    message(FATAL_ERROR "kestrel-conformance's failure of ${p} does not name its contract point:\n${out}")
  endif()
endforeach()
string(REGEX MATCHALL "\\[       OK \\] careless\\." held "${out}")
list(LENGTH held n_held)
if(n_held LESS 9)
  message(FATAL_ERROR "only ${n_held} of the careless planner's 9 kept points passed:\n${out}")
endif()

# `kestrel plugins --check`: a line per point, "  FAIL <point> <contract>: <why>"; exit 1.
execute_process(COMMAND ${KESTREL} plugins --check careless --path ${PLUGIN}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "kestrel plugins --check careless exited ${rc}, not 1:\n${out}\n${err}")
endif()
points_in(failed "${out}" "\n  FAIL +[a-z0-9_.]+" "^\n  FAIL +")
require_same("kestrel plugins --check" "${failed}" "${out}")
string(REGEX MATCHALL "\n  pass +[a-z0-9_.]+" held "${out}")
list(LENGTH held n_held)
if(n_held LESS 9)
  message(FATAL_ERROR "kestrel plugins --check: only ${n_held} of 9 kept points passed:\n${out}")
endif()
message(STATUS "the careless planner fails exactly ${expected}; ${n_held} points hold")
