# kestrel_write_hop_pipeline(FILE PLUGIN_PATHS CONTROL): a short flight
# (take off, 3 m across, land) on the framework's test plugins, with
# CONTROL as the control slot's section: for the tests that fly a plugin
# they install or record a flight for another (include() this file).
function(kestrel_write_hop_pipeline file plugin_paths control)
  file(WRITE ${file} "name: hop\nplugin_paths: [${plugin_paths}]\nseed: 5\n"
    "hardware: {plugin: testbed}\nodometry: {plugin: truth_echo, latency: 0.02}\nmapping: {plugin: point_map}\n"
    "estimation: {plugin: passthrough}\nplanning: {plugin: straight_line, latency: 0.1}\ntracking: {plugin: follow}\n"
    "control: ${control}\n"
    "mission:\n  name: hop\n  max_time: 60\n  tasks:\n    - {type: takeoff}\n    - {type: goto, position: [3, 1, 1.5]}\n"
    "    - {type: land}\n")
endfunction()
