#include "gicp_pair.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "base_covariance.hpp"
#include "degeneracy.hpp"
#include "scan_checks.hpp"
#include "scan_matcher.hpp"

namespace kestrel::gicp {

namespace {
void check(const Scan& scan, const char* which) {
  try {
    odom::check_scan(scan, std::nullopt);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(which) + " scan: " + e.what());
  }
}

std::vector<Vec3f> points_in(const Scan& scan, const Iso3& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  std::vector<Vec3f> out;
  out.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) out.push_back(Tf * Vec3f(p.x, p.y, p.z));
  return out;
}

/// The configs of the schedule, coarsest first, the configured one last
/// (GicpConfig::pair_coarse_stages): voxels and gate geometrically from
/// pair_coarse_voxel / pair_coarse_correspondence to the configured values.
std::vector<GicpConfig> schedule(const GicpConfig& cfg) {
  const int coarse = cfg.pair_coarse_stages;
  std::vector<GicpConfig> stages;
  for (int i = 0; i < coarse; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(coarse);  // 0: the coarsest
    auto between = [s](double from, double to) { return std::pow(from, 1.0 - s) * std::pow(to, s); };
    GicpConfig c = cfg;
    c.scan_voxel = between(cfg.pair_coarse_voxel, cfg.scan_voxel);
    c.map_voxel = between(cfg.pair_coarse_voxel, cfg.map_voxel);
    c.max_correspondence = between(cfg.pair_coarse_correspondence, cfg.max_correspondence);
    stages.push_back(c);
  }
  stages.push_back(cfg);
  return stages;
}

/// Which of two final alignments keeps more of the source: an accepted one
/// over a rejected one, then the inlier ratio, then the RMS.
bool better(const MatchResult& a, const MatchResult& b) {
  if (a.accepted() != b.accepted()) return a.accepted();
  if (a.fitness.inliers != b.fitness.inliers) return a.fitness.inliers > b.fitness.inliers;
  return a.fitness.rms < b.fitness.rms;
}
}  // namespace

OdometryEstimate register_pair(const GicpConfig& cfg, const Iso3& T_base_lidar, const Scan& target, const Scan& source,
                               const Iso3& initial, std::vector<Vec3f>* source_in_target) {
  cfg.validate();
  check(target, "target");
  check(source, "source");
  const std::vector<Vec3f> target_points = points_in(target, T_base_lidar);  // the target's base_link is the frame
  const std::vector<Vec3f> source_points = points_in(source, Iso3::Identity());
  const Iso3 guess = initial * T_base_lidar;  // the source's LiDAR in it
  // One matcher per stage, its target (voxel filter, kd-tree, covariances)
  // built once for all the starts.
  const std::vector<GicpConfig> stages = schedule(cfg);
  std::vector<std::unique_ptr<ScanMatcher>> matchers;
  for (const GicpConfig& c : stages) {
    matchers.push_back(std::make_unique<ScanMatcher>(c, true));
    matchers.back()->set_target(target_points);
    matchers.back()->set_source(source_points);
  }
  // The starts (GicpConfig::pair_yaw_start): the guess turned about the
  // target's vertical through the source sensor. A street lets a source 15
  // degrees off slide along it into a minimum that fits it only in part;
  // from the start on the right side of the truth the schedule turns it back.
  std::vector<double> yaws = {0.0};
  if (cfg.pair_yaw_start > 0) yaws = {0.0, cfg.pair_yaw_start, -cfg.pair_yaw_start};
  const Vec3 pivot = guess.translation();
  MatchResult r;
  bool have = false;
  for (const double yaw : yaws) {
    Iso3 turn = Iso3::Identity();
    turn.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
    turn.translation() = pivot - turn.linear() * pivot;
    Iso3 T = turn * guess;
    MatchResult last;
    for (const std::unique_ptr<ScanMatcher>& matcher : matchers) {
      // A coarse stage counts only for where it leaves the source (its
      // fitness, at its own gate, judges nothing): the final stage decides.
      // GICP that gave up leaves T where it was.
      last = matcher->align(T);
      T = last.T;
    }
    if (!have || better(last, r)) {
      r = last;
      have = true;
    }
  }

  OdometryEstimate est;
  est.t = source.stamp;
  Iso3 T = r.T;
  Mat6 information = r.fitness.information;
  if (r.accepted()) {
    const odom::DegeneracyReport d = odom::check_degeneracy(information, cfg.degeneracy_ratio);
    est.degenerate = d.degenerate;
    est.note = d.note;
  } else {
    // The guess is no measurement: no information.
    est.degenerate = true;
    est.note = "GICP rejected: " + r.failure + "; the initial guess returned, no information; ";
    T = guess;
    information.setZero();
  }
  est.covariance = base_covariance(information, T, T_base_lidar);
  est.pose = Pose::from_iso(T * T_base_lidar.inverse());
  if (source_in_target) *source_in_target = points_in(source, T);
  return est;
}

}  // namespace kestrel::gicp
