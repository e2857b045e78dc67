#pragma once
// A Context for plugin unit tests (in the tree and out of it): a settable
// clock and seed, no ground truth unless a test sets one, identity LiDAR extrinsic, and every log
// message kept so a test can assert what a plugin reported.
#include <string>
#include <utility>
#include <vector>

#include "kestrel/context.hpp"

namespace kestrel::testing {

class RecordingContext final : public Context {
 public:
  explicit RecordingContext(uint64_t seed = 1) : seed_(seed) {}

  double t = 0.0;  ///< what now() returns; tests advance it
  std::string world;  ///< what world_file() returns (a simulator needs one)
  const GroundTruthSource* truth = nullptr;  ///< what ground_truth() returns (not owned)
  std::vector<std::pair<LogLevel, std::string>> logs;

  double now() const override { return t; }
  void log(LogLevel level, const std::string& msg) override { logs.emplace_back(level, msg); }
  uint64_t seed() const override { return seed_; }
  bool simulated() const override { return true; }
  const GroundTruthSource* ground_truth() const override { return truth; }
  std::string resolve_path(const std::string& p) const override { return p; }
  std::string world_file() const override { return world; }
  Iso3 lidar_extrinsic() const override { return Iso3::Identity(); }

  /// True if a message at `level` or above contains `text`.
  bool logged(LogLevel level, const std::string& text) const {
    for (const auto& [l, m] : logs)
      if (l >= level && m.find(text) != std::string::npos) return true;
    return false;
  }

 private:
  uint64_t seed_;
};

}  // namespace kestrel::testing
