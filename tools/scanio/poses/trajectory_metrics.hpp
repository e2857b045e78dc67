#pragma once
// Trajectory error metrics as evo computes them (evo_ape / evo_rpe):
//  - association by nearest time stamp within max_dt,
//  - ATE: translation RMSE after the SE(3) Umeyama alignment of the
//    estimate's positions onto the reference's (no scale),
//  - RPE per distance: pose pairs (i, j) where j is the first pose at least
//    `delta` metres of reference path after i; the error is the translation
//    of (Q_i^-1 Q_j)^-1 (P_i^-1 P_j).
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::odom {

struct PosePair {
  Pose ref, est;
  double t;
};

/// Pairs each estimate with the reference pose nearest in time (|dt| <= max_dt).
std::vector<PosePair> associate(const std::vector<StampedPose>& reference, const std::vector<StampedPose>& estimate,
                                double max_dt = 0.01);

struct AteResult {
  double rmse = 0, mean = 0, median = 0, max = 0;
  Iso3 alignment = Iso3::Identity();  ///< maps estimate into reference
  size_t pairs = 0;
};
/// Throws std::invalid_argument with fewer than 3 pairs.
AteResult absolute_trajectory_error(const std::vector<PosePair>& pairs, bool align = true);

struct RpeResult {
  double trans_rmse = 0, trans_mean = 0;  ///< m per `delta` metres
  double rot_rmse_deg = 0;                ///< deg per `delta` metres
  double drift_percent = 0;               ///< trans_mean / delta * 100
  size_t pairs = 0;
};
/// Throws std::invalid_argument for delta <= 0 or a path shorter than delta.
RpeResult relative_pose_error(const std::vector<PosePair>& pairs, double delta);

/// KITTI-style drift (the odometry benchmark's t_err and r_err): for start
/// poses every `step` pairs and each segment length L, the first pose at least
/// L metres of reference path later; the relative pose error's translation in
/// % of L and rotation in deg/m, averaged over every such segment.
struct DriftResult {
  double trans_percent = 0;  ///< translational drift, % of distance
  double rot_deg_per_m = 0;
  size_t segments = 0;
  std::vector<double> lengths;  ///< the segment lengths that fit the path
};
/// Lengths longer than the path are skipped; throws std::invalid_argument if none fits.
DriftResult kitti_drift(const std::vector<PosePair>& pairs, const std::vector<double>& lengths, size_t step = 10);

/// Length of the reference path.
double path_length(const std::vector<PosePair>& pairs);

}  // namespace kestrel::odom
