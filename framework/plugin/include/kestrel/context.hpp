#pragma once
// What the executive offers a plugin: the clock, the log, the seed, paths and
// (only to plugins flagged kNeedsGroundTruth, only in simulation) ground truth.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "kestrel/ground_truth.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

using Json = nlohmann::json;

enum class LogLevel { Debug, Info, Warn, Error };
const char* to_string(LogLevel l);

/// The thread contract (issue 24; tests/framework/context_threads_test.cpp
/// runs it under ThreadSanitizer's eyes): now(), log(), seed(), simulated(),
/// ground_truth(), resolve_path(), world_file() and lidar_extrinsic() may be
/// called from any thread, the plugin's own included, at any time between
/// configure() and deactivate(). now() on a slot's worker reads the time the
/// call was made at; from a plugin's own thread, the loop's latest tick. A
/// log line from a worker is written when the loop takes the call's result
/// (the recording's order does not depend on the threads); from a plugin's
/// own thread, at once. The GroundTruthSource a plugin gets is only safe on
/// the loop's thread (asking for it keeps the plugin's calls there).
class Context {
 public:
  virtual ~Context() = default;
  /// The executive's clock: simulated seconds in simulation, wall seconds in deployment.
  virtual double now() const = 0;
  /// Logs a message; Warn and Error also reach the flight recorder's event channel.
  virtual void log(LogLevel level, const std::string& msg) = 0;
  /// The run's seed; a plugin derives all its randomness from it.
  virtual uint64_t seed() const = 0;
  /// True when the hardware is simulated.
  virtual bool simulated() const = 0;
  /// Non-null only for plugins whose descriptor sets kNeedsGroundTruth, on simulated hardware.
  virtual const GroundTruthSource* ground_truth() const = 0;
  /// Resolves a path written in the config relative to that config file.
  virtual std::string resolve_path(const std::string& path) const = 0;
  /// The config's `world:` entry resolved to a file path ("" if none).
  virtual std::string world_file() const = 0;
  /// Pose of the LiDAR in base_link (known after the hardware is configured).
  virtual Iso3 lidar_extrinsic() const = 0;
};

}  // namespace kestrel
