# Flies the test pipeline and checks that the report's plots and page exist.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/p.yaml "name: hop\nplugin_paths: [${PLUGINS}]\nhardware: {plugin: testbed}\n"
  "odometry: {plugin: truth_echo, latency: 0.02}\nmapping: {plugin: point_map}\nestimation: {plugin: passthrough}\n"
  "planning: {plugin: straight_line, latency: 0.1}\ntracking: {plugin: follow}\ncontrol: {plugin: pd}\n"
  "mission:\n  name: hop\n  tasks:\n    - {type: takeoff}\n    - {type: goto, position: [3, 1, 1.5]}\n    - {type: land}\n")
execute_process(COMMAND ${KESTREL} run ${WORK}/p.yaml --quiet --out ${WORK}/out RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kestrel run failed (${rc}):\n${out}\n${err}")
endif()
foreach(f report.html topdown.png velocity.png odometry.png planning.png events.png summary.json)
  if(NOT EXISTS ${WORK}/out/${f})
    message(FATAL_ERROR "kestrel run did not write ${f}:\n${out}\n${err}")
  endif()
endforeach()
file(READ ${WORK}/out/report.html page)
if(NOT page MATCHES "SUCCESS" OR NOT page MATCHES "topdown.png")
  message(FATAL_ERROR "report.html lacks the verdict or the plots")
endif()
# A world with a moving actor (indoor_gate's person) gets the replanning plot:
# a recording of a few plans past the doorway, reported by `kestrel report`.
file(MAKE_DIRECTORY ${WORK}/actor)
set(lines "{\"ch\":\"meta\",\"t\":0.0,\"world\":\"${SOURCE}/configs/worlds/indoor_gate.yaml\"}\n")
foreach(k RANGE 6 9)
  string(APPEND lines "{\"ch\":\"plan\",\"t\":${k}.0,\"status\":\"exact_solution\",\"points\":[[-4,10,1.8],[-2,10,2.5],[0,10,3.3],[2,10,3.3]]}\n")
  string(APPEND lines "{\"ch\":\"truth\",\"t\":${k}.0,\"p\":[-${k},10,1.8],\"v\":[1,0,0]}\n")
endforeach()
file(WRITE ${WORK}/actor/flight.jsonl "${lines}")
execute_process(COMMAND ${KESTREL} report ${WORK}/actor RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/actor/replanning.png)
  message(FATAL_ERROR "kestrel report drew no replanning plot for a world with a person (${rc}):\n${out}\n${err}")
endif()
# The top-down view draws every obstacle the map held during the flight, not
# only the last snapshot's (the voxel window forgets what it left behind):
# two snapshots sharing one cell give three.
file(MAKE_DIRECTORY ${WORK}/maps)
file(WRITE ${WORK}/maps/flight.jsonl
  "{\"ch\":\"truth\",\"t\":0.0,\"p\":[0,0,1],\"v\":[0,0,0]}\n"
  "{\"ch\":\"truth\",\"t\":10.0,\"p\":[9,0,1],\"v\":[0,0,0]}\n"
  "{\"ch\":\"map\",\"t\":5.0,\"resolution\":0.25,\"count\":2,\"centres\":[[1,1,1.5],[2,2,1.5]]}\n"
  "{\"ch\":\"map\",\"t\":10.0,\"resolution\":0.25,\"count\":2,\"centres\":[[2,2,1.5],[8,1,1.5]]}\n")
execute_process(COMMAND ${KESTREL} report ${WORK}/maps RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "obstacles: 3 cells mapped \\(union of 2 map snapshots\\)")
  message(FATAL_ERROR "kestrel report did not draw the union of the map snapshots (${rc}):\n${out}\n${err}")
endif()
