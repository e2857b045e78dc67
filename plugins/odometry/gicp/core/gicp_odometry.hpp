#pragma once
// Baseline LiDAR odometry: each sweep is deskewed with a constant-velocity
// model (constant_velocity.hpp) and registered scan-to-local-map with PCL's
// Generalized ICP (Segal et al. 2009) by scan_matcher.hpp, which also judges
// the fit and gives its information. The local map is the union of the last
// keyframes, voxel filtered.
#include <memory>
#include <optional>
#include <vector>

#include "gicp_config.hpp"
#include "kestrel/types.hpp"

namespace kestrel::gicp {

class GicpOdometry {
 public:
  GicpOdometry(const GicpConfig& cfg, const Iso3& T_base_lidar);
  ~GicpOdometry();
  GicpOdometry(const GicpOdometry&) = delete;
  GicpOdometry& operator=(const GicpOdometry&) = delete;

  void add_imu(const ImuSample& imu);
  /// base_link at scan.end_time() relative to base_link at the first scan
  /// (identity there); throws std::invalid_argument for bad input. A
  /// registration that did not converge or does not fit the map leaves the
  /// constant-velocity prediction, flagged degenerate with the reason, with
  /// no information (a covariance of about 1e6).
  OdometryEstimate process(const Scan& scan);
  const std::vector<Vec3f>& deskewed_last_scan() const { return deskewed_; }
  int keyframes_added() const { return keyframes_added_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<Vec3f> deskewed_;
  int keyframes_added_ = 0;
};

}  // namespace kestrel::gicp
