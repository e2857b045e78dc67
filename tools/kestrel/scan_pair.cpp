#include "scan_pair.hpp"

#include <stdexcept>

#include "kestrel/slots/odometry.hpp"
#include "offline_support.hpp"

namespace kestrel::cli {

namespace {
/// The generic path for a plugin without register_scans: the target as the
/// first sweep, then the source moved by the guess into the target's frame
/// right after it, so the plugin only has to find what the guess got wrong,
/// from rest, as it would between two sweeps.
ScanPairResult through_sequence(Odometry& odo, const Scan& target, const Scan& source, const Iso3& initial,
                                bool want_points) {
  Scan first = target;
  first.seq = 0;
  first.stamp = 0.0;
  Scan second = source;
  second.seq = 1;
  second.stamp = first.end_time();
  for (LidarPoint& p : second.points) {
    const Vec3 q = initial * Vec3(p.x, p.y, p.z);
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
  }
  odo.on_scan(first);
  const std::optional<OdometryEstimate> est = odo.on_scan(second);
  if (!est) throw std::runtime_error("the odometry plugin gave no pose for the source scan");
  ScanPairResult r;
  r.method = "on_scan";
  // The plugin's pose is of the moved source's end relative to the target's end (identity).
  r.T_target_source = est->pose.iso() * initial;
  r.covariance = est->covariance;
  r.degenerate = est->degenerate;
  r.note = est->note;
  if (want_points) {
    std::vector<Vec3f> at_end;
    if (!odo.deskewed_last_scan(second, &at_end) || at_end.size() != second.points.size()) {
      // No deskewing: the moved source, rigidly.
      at_end.clear();
      for (const LidarPoint& p : second.points) at_end.emplace_back(p.x, p.y, p.z);
    }
    r.source_in_target.reserve(at_end.size());
    for (const Vec3f& p : at_end) r.source_in_target.push_back((est->pose.iso() * p.cast<double>()).cast<float>());
  }
  return r;
}
}  // namespace

ScanPairResult register_scan_pair(PluginRegistry& registry, const std::string& plugin, const Params& params,
                                  const Scan& target, const Scan& source, const Iso3& initial, bool want_points) {
  const PluginInfo& info = registry.find("odometry", plugin);
  if (info.flags & kNeedsGroundTruth)
    throw std::invalid_argument("odometry plugin '" + plugin +
                                "' needs the simulator's ground truth; it cannot register recorded scans");
  std::shared_ptr<Odometry> odo = registry.create<Odometry>("odometry", plugin);
  OfflineContext ctx(plugin, Iso3::Identity());
  odo->configure(params, ctx);
  odo->activate();
  ScanPairResult r;
  std::vector<Vec3f> points;
  const std::optional<OdometryEstimate> est =
      odo->register_scans(target, source, Pose::from_iso(initial), want_points ? &points : nullptr);
  if (est) {
    r.method = "register_scans";
    r.T_target_source = est->pose.iso();
    r.covariance = est->covariance;
    r.degenerate = est->degenerate;
    r.note = est->note;
    r.source_in_target = std::move(points);
  } else {
    r = through_sequence(*odo, target, source, initial, want_points);
  }
  odo->deactivate();
  return r;
}

}  // namespace kestrel::cli
