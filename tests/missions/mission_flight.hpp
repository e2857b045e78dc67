#pragma once
// One mission config flown through the executive on the real plugins, for the
// mission tests: each test reads the channels of flight.jsonl it needs, line by
// line, and the summary.
#include <functional>
#include <fstream>
#include <string>

#include "kestrel/config.hpp"
#include "kestrel/executive.hpp"
#include "temp_dir.hpp"

namespace kestrel::mission_test {

/// The outcome of a flight: what run_pipeline returned and summary.json.
struct Flown {
  bool success = false;
  std::string failure;
  Json summary;
  /// Config keys no code path read during the flight ("section.key",
  /// "slot.params.key", "mission.tasks[i].key"): a validated, documented
  /// parameter that does nothing (issue 24).
  std::vector<std::string> unread;
};

inline Vec3 vec(const Json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }

/// Flies `config` (a path, absolute or relative to the source tree) and hands
/// every line of its flight.jsonl to `on_record`. The recording goes to
/// `keep_dir` when it is not empty (for plots), else to a folder removed at exit.
inline Flown fly(const std::string& config, const std::function<void(const Json&)>& on_record,
                 const std::string& keep_dir = "") {
  const std::string path = config[0] == '/' ? config : std::string(KESTREL_SOURCE_DIR) + "/" + config;
  const PluginRegistry registry({KESTREL_PLUGIN_DIR}, false);
  const PipelineConfig cfg = load_pipeline(path, registry);
  static TempDir scratch;  // kept for the process
  const std::string dir = keep_dir.empty() ? scratch.path() : keep_dir;
  RunOptions o;
  o.out_dir = dir;
  o.progress = false;
  const RunResult result = run_pipeline(cfg, registry, o);
  Flown f;
  f.success = result.success;
  f.failure = result.failure;
  auto note = [&](const std::string& where, const Params& p) {
    for (const std::string& k : p.unread()) f.unread.push_back(where + "." + k);
  };
  note("supervisor", cfg.supervisor);
  note("recorder", cfg.recorder);
  note("timing", cfg.timing);
  note("scan_filter", cfg.scan_filter);
  for (const auto& [slot, sc] : cfg.slots) note(slot + ".params", sc.params);
  for (size_t i = 0; i < cfg.mission.tasks.size(); ++i)
    note("mission.tasks[" + std::to_string(i) + "]", cfg.mission.tasks[i].params);
  std::ifstream in(dir + "/flight.jsonl");
  for (std::string line; std::getline(in, line);) on_record(Json::parse(line));
  std::ifstream s(dir + "/summary.json");
  s >> f.summary;
  return f;
}

}  // namespace kestrel::mission_test
