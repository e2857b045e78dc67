#pragma once
// One GICP alignment of a point set onto a fixed target, judged: did GICP
// really converge, how much of the source lies on the target, and the
// information of the pose from the correspondences it ends with. PCL stays
// inside scan_matcher.cpp (it compiles slowly); callers pass plain points.
#include <memory>
#include <string>
#include <vector>

#include "gicp_config.hpp"
#include "kestrel/types.hpp"

namespace kestrel::gicp {

/// The points in voxels of `leaf` m, one centroid each.
std::vector<Vec3f> voxel_filter(const std::vector<Vec3f>& points, double leaf);

/// How a source sits on the target at one pose: each source point's nearest
/// target point within max_correspondence is its correspondence (an inlier),
/// its residual the distance to the target's local plane there (the plane of
/// GICP's covariance of that target point).
struct Fitness {
  size_t points = 0;        ///< source points (after the voxel filter)
  size_t inliers = 0;
  double inlier_ratio = 0;  ///< inliers / points
  double rms = 0;           ///< m, point-to-plane RMS over the inliers
  /// Gauss-Newton information of the pose from the inliers, in GICP's own
  /// metric (its combined plane covariances, see scan_matcher.cpp), scaled so
  /// that a residual along a normal both clouds agree on has 1 sigma =
  /// point_noise. Order [position, rotation]: the source origin's position
  /// and a rotation about it, in target axes.
  Mat6 information = Mat6::Zero();
};

struct MatchResult {
  Iso3 T = Iso3::Identity();  ///< the source frame in the target frame, as GICP left it
  int iterations = 0;
  /// GICP stopped because its last step was below both epsilons, and not
  /// because it ran out of iterations or gave up (see scan_matcher.cpp).
  bool converged = false;
  double last_translation_step = 0;  ///< m, largest change of a translation entry in the last iteration
  double last_rotation_step = 0;     ///< largest change of a rotation-matrix entry
  Fitness fitness;                   ///< at T
  std::string failure;               ///< why T is not to be trusted; empty when accepted
  bool accepted() const { return failure.empty(); }
};

class ScanMatcher {
 public:
  /// fast_search: the kd-trees answer single queries without PCL's
  /// per-query OpenMP overhead (scan_matcher.cpp; the same neighbours).
  explicit ScanMatcher(const GicpConfig& cfg, bool fast_search = false);
  ~ScanMatcher();
  ScanMatcher(const ScanMatcher&) = delete;
  ScanMatcher& operator=(const ScanMatcher&) = delete;

  /// The fixed cloud, in its own frame; voxel filtered at map_voxel. Its
  /// kd-tree and GICP covariances are built once, at the next align().
  void set_target(const std::vector<Vec3f>& points);
  bool has_target() const;
  /// Aligns `source` (voxel filtered at scan_voxel) from `guess`, the source
  /// frame in the target frame, and judges the result against the config's
  /// epsilons, min_inlier_ratio and max_inlier_rms. Needs a target.
  MatchResult align(const std::vector<Vec3f>& source, const Iso3& guess);
  /// The same in two steps, for one source aligned from several guesses (a
  /// pair's starts): set_source() voxel filters it, and its kd-tree and
  /// GICP covariances, built at the first align(guess), serve every later
  /// one until the next set_source().
  void set_source(const std::vector<Vec3f>& source);
  MatchResult align(const Iso3& guess);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kestrel::gicp
