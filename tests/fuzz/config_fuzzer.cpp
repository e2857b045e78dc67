// The pipeline config loader (framework/src/config.cpp, yaml_tree.cpp) with
// its includes: the input is main.yaml, beside a fixed base.yaml it may
// include (the seeds do), and it may include itself (a cycle).
#include <cstring>

#include "fuzz_input.hpp"
#include "kestrel/config.hpp"
#include "kestrel/loader.hpp"

namespace {
// A complete pipeline, as configs/ write one, for main.yaml to override.
constexpr char kBase[] = R"(seed: 7
world: world.yaml
rates: {scan: 10, imu: 200, estimator: 200, planner: 1, tracker: 50, controller: 100}
timing: {step: 0.005}
hardware: {plugin: sim, params: {lidar: os0_128}}
odometry: {plugin: mars}
mapping: {plugin: voxel_window, params: {resolution: 0.25}}
estimation: {plugin: eskf}
planning: {plugin: lattice}
tracking: {plugin: waypoint_sampler}
control: {plugin: time_optimal}
mission:
  name: base
  max_time: 60
  tasks:
    - {type: takeoff, altitude: 1.5}
    - {type: land}
)";
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kestrel::fuzz::write_scratch("base.yaml", kBase);
  kestrel::fuzz::write_scratch("world.yaml", "name: empty\n");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // A config's plugin_paths are dlopen()ed: the fuzzer must not load
  // whatever library a mutation names.
  if (text.find("plugin_paths") != std::string_view::npos) return -1;
  const std::string path = kestrel::fuzz::write_scratch("main.yaml", text);
  // No plugins: every slot is then an error, after the whole file was read.
  static const kestrel::PluginRegistry registry({}, false);
  try {
    kestrel::load_pipeline(path, registry);
  } catch (const kestrel::ConfigErrors& e) {
    for (const kestrel::ConfigIssue& i : e.issues)
      if (i.message.empty()) kestrel::fuzz::require_clear(e, "a message for every issue");
  }
  return 0;
}
