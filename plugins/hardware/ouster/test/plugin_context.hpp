#pragma once
// The Context the ouster plugin tests configure it with: paths as given,
// log lines kept.
#include <string>
#include <vector>

#include "kestrel/context.hpp"

namespace kestrel::ouster::testing {

class PluginContext : public Context {
 public:
  std::vector<std::string> logs;
  double now() const override { return 0.0; }
  void log(LogLevel, const std::string& m) override { logs.push_back(m); }
  uint64_t seed() const override { return 1; }
  bool simulated() const override { return false; }
  const GroundTruthSource* ground_truth() const override { return nullptr; }
  std::string resolve_path(const std::string& p) const override { return p; }
  std::string world_file() const override { return ""; }
  Iso3 lidar_extrinsic() const override { return Iso3::Identity(); }
};

}  // namespace kestrel::ouster::testing
