#pragma once
// What the offline commands (odometry, eval-poses, export-sequence) share:
// plugin parameters from a file and key=value words, a Context for a plugin
// run outside the executive, and running a plot script.
#include <string>
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/params.hpp"

namespace kestrel::cli {

/// `text` as a number, all of it. Throws std::invalid_argument "WHERE: 'text' is not a number".
double number(const std::string& text, const std::string& where);

/// The schema's defaults, overridden by `file` (YAML: a map of parameters, or
/// a pipeline config whose `<slot>: params:` section is used) and then by
/// "key=value" words. Values are typed and range-checked as the schema says.
/// Throws std::invalid_argument naming the plugin, the key and what is wrong.
Params plugin_params(const ParamSchema& schema, const std::string& slot, const std::string& plugin,
                     const std::string& file, const std::vector<std::string>& overrides);

/// A plugin's world outside a flight: the clock is the data's (set by the
/// caller), no ground truth, messages to stderr (the first few of each level).
class OfflineContext final : public Context {
 public:
  OfflineContext(std::string source, const Iso3& lidar_extrinsic) : source_(std::move(source)), extrinsic_(lidar_extrinsic) {}
  double t = 0.0;  ///< what now() returns
  double now() const override { return t; }
  void log(LogLevel level, const std::string& msg) override;
  uint64_t seed() const override { return 1; }
  bool simulated() const override { return false; }
  const GroundTruthSource* ground_truth() const override { return nullptr; }
  std::string resolve_path(const std::string& path) const override { return path; }
  std::string world_file() const override { return ""; }
  Iso3 lidar_extrinsic() const override { return extrinsic_; }
  /// Messages not printed (beyond the first few), for the summary.
  int suppressed() const { return suppressed_; }

 private:
  std::string source_;
  Iso3 extrinsic_;
  int printed_ = 0, suppressed_ = 0;
};

/// Runs tools/report/<script> (source tree or install) with /usr/bin/python3;
/// returns its exit status, 1 if the script is missing.
int run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace kestrel::cli
