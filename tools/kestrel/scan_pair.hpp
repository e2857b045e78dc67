#pragma once
// Two scans registered with any odometry plugin: what `kestrel register`
// runs and what the real-data tests call, so that both take one path.
#include <optional>
#include <string>
#include <vector>

#include "kestrel/loader.hpp"
#include "kestrel/params.hpp"
#include "kestrel/types.hpp"

namespace kestrel::cli {

struct ScanPairResult {
  Iso3 T_target_source = Iso3::Identity();  ///< the source at source.stamp in the target's frame
  Mat6 covariance = Mat6::Identity();       ///< [position, rotation]
  bool degenerate = false;
  std::string note;
  /// "register_scans" (the plugin's own pair registration) or "on_scan"
  /// (both scans fed as a sequence, the source moved by the guess).
  std::string method;
  std::vector<Vec3f> source_in_target;  ///< with want_points: each source point in the target frame
};

/// A fresh instance of odometry plugin `plugin`, configured with `params`
/// (the LiDAR frame is base_link: the scans are in the sensor's frame),
/// registers `source` onto `target` from `initial` (T_target_source).
/// Throws std::invalid_argument for an unknown plugin, one that needs ground
/// truth, or bad scans; std::runtime_error when the plugin gives no pose.
ScanPairResult register_scan_pair(PluginRegistry& registry, const std::string& plugin, const Params& params,
                                  const Scan& target, const Scan& source, const Iso3& initial, bool want_points);

}  // namespace kestrel::cli
