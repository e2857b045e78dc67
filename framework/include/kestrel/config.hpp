#pragma once
// The pipeline configuration: what a user edits (configs/*.yaml). Loaded with
// its includes, validated against the framework's schema and every named
// plugin's schema before any plugin is built. Every error of a file is
// reported at once, as FILE:LINE:COL: error: ..., with the closest valid key
// suggested for a typo. Nothing the user wrote is silently ignored.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/loader.hpp"
#include "kestrel/params.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

struct SourceLoc {
  std::string file;
  int line = 0;  ///< 1-based; 0 = unknown
  int col = 0;   ///< 1-based
};

struct ConfigIssue {
  SourceLoc loc;
  std::string message;
  std::string format() const;  ///< "FILE:LINE:COL: error: message"
};

/// All problems of one config, in file order.
struct ConfigErrors : std::runtime_error {
  explicit ConfigErrors(std::vector<ConfigIssue> issues);
  std::vector<ConfigIssue> issues;
};

/// Execution rates, Hz (the paper's Fig. 2).
struct Rates {
  double scan = 10, imu = 50, estimator = 50, planner = 1, tracker = 10, controller = 50;
};

struct SlotConfig {
  std::string plugin;
  Params params;
  double latency = 0.0;  ///< compute time charged to simulated time, s (fixed, so runs are bit-exact)
  SourceLoc loc;
};

/// One mission task (takeoff, goto, hover, rotate, land) with its parameters.
struct MissionTask {
  std::string type;
  Params params;
  SourceLoc loc;
};

/// One injected fault (`faults:`, docs/faults.md): a named failure of one
/// part of the pipeline at a given time, to show what the supervisor does.
struct FaultSpec {
  std::string type;
  Params params;
  SourceLoc loc;
};

struct MissionConfig {
  std::string name;
  double max_time = 600.0;  ///< s; the mission fails when it is exceeded
  double goal_miss_fraction = 0.02;  ///< of the distance flown: a reached goal missed by more by the truth fails the run
  double goal_miss_floor = 1.0;      ///< m, the least miss goal_miss_fraction allows
  std::vector<MissionTask> tasks;
};

struct PipelineConfig {
  std::string file;  ///< absolute path of the top file
  std::string dir;   ///< its folder: relative paths resolve from here
  uint64_t seed = 1;
  std::string world;  ///< resolved path, "" if none
  std::vector<std::string> plugin_paths;
  Rates rates;
  std::map<std::string, SlotConfig> slots;  ///< slot name -> plugin and params
  /// `lidar:`, a second hardware plugin whose scans fly instead of the
  /// hardware's own (a vehicle: `mavlink` for the autopilot, `ouster` for the
  /// LiDAR). Empty: the hardware's own scans.
  std::optional<SlotConfig> lidar;
  MissionConfig mission;
  Params supervisor;  ///< see framework_schemas.cpp
  Params recorder;
  Params timing;
  Params scan_filter;  ///< what the map is given of each sweep (scan_filter_schema)
  std::vector<FaultSpec> faults;  ///< injected faults, in file order (usually none)
};

/// Loads and validates `path`. Throws ConfigErrors (all issues) or
/// std::runtime_error for an unreadable file.
PipelineConfig load_pipeline(const std::string& path, const PluginRegistry& registry);

/// `path` merged with its `include:` files as load_pipeline merges them, as
/// one YAML document (a profile or another partial file works too; nothing
/// is validated): what the offline tools read a plugin's parameters from.
/// Throws ConfigErrors for parse errors and include cycles, naming FILE:LINE.
std::string merged_config_yaml(const std::string& path);

/// The framework's own sections' schemas (for docs/configuration.md and `kestrel plugins`).
const ParamSchema& rates_schema();
const ParamSchema& supervisor_schema();
const ParamSchema& recorder_schema();
const ParamSchema& timing_schema();
const ParamSchema& scan_filter_schema();
const ParamSchema& mission_schema();
/// Schema of one mission task type; nullptr for an unknown type.
const ParamSchema* task_schema(const std::string& type);
const std::vector<std::string>& task_types();
/// Schema of one fault type (`faults:`); nullptr for an unknown type.
const ParamSchema* fault_schema(const std::string& type);
const std::vector<std::string>& fault_types();
/// Top-level keys of a pipeline file.
const std::vector<std::string>& top_level_keys();

}  // namespace kestrel
