#pragma once
// Joint registration of the sliding window's scans against the local
// surfel map, by optimising the spline's free control points with Ceres.
//
// Each round associates every scan surfel (placed on the spline at its own
// time) with the nearest map surfel of the same level, and linearises the
// surfel-to-surfel residuals  r = Omega^(1/2) (R(t) mu_s + p(t) - mu_m),
// Omega = (Sigma_m + R Sigma_s R^T)^-1, robustly weighted (IRLS), around the
// pose of each intra-scan segment (a surfel a few ms off the segment time is
// moved by the spline's current twist). Ceres then solves for the control
// points through the exact spline pose at each segment's time, with a
// second-difference motion prior and, where the IMU gave one, a roll/pitch
// prior, and along the last sweep's unlocalizable directions the
// estimator's position where given (axis_prior.hpp); rounds repeat until the newest pose settles (MarsConfig::
// convergence_position / _rotation) or cfg.iterations rounds ran.
#include <vector>

#include "mars_config.hpp"
#include "spline.hpp"
#include "surfel_map.hpp"
#include "axis_prior.hpp"
#include "tilt_prior.hpp"

namespace kestrel::mars {

/// A spline sample's pose (sensor in map) as an isometry.
inline Iso3 to_iso(const SplineSample<double>& s) {
  Iso3 T = Iso3::Identity();
  T.linear() = s.q.normalized().toRotationMatrix();
  T.translation() = s.p;
  return T;
}

/// One sweep in the registration window.
struct WindowScan {
  double stamp = 0.0;
  double period = 0.1;
  std::vector<ScanSurfel> surfels;   ///< sorted by segment
  /// What every round reads of each surfel, side by side (index_segments):
  /// a ScanSurfel is three cache lines, of which a round needs 40 bytes.
  struct Placed {
    Eigen::Vector3d mean;
    double time;
    int level;
  };
  std::vector<Placed> placed;
  std::vector<int> segment_begin;    ///< index into surfels, size segments+1
  std::vector<double> segment_time;  ///< absolute mean time of each segment
  std::vector<TiltObservation> tilt; ///< the IMU's up direction during the sweep (none without IMU)
  // Association cache: a surfel keeps its map partner until it moves by a
  // fraction of its cell or the map changes (rounds mostly move surfels by mm).
  // One record per surfel, side by side: every round reads all of them.
  struct Partner {
    Eigen::Matrix3d omega;  ///< (Sigma_m + R Sigma_s R^T)^-1 at association
    /// A line pair's second-narrowest direction, scaled so that omega less its
    /// outer product is the line's narrowest direction alone (pair_information)
    Eigen::Vector3f line_cross = Eigen::Vector3f::Zero();
    Eigen::Vector3d mean;   ///< the partner's mean (saves a cache miss on the map per round)
    Eigen::Vector3f at;     ///< where the surfel was when associated
    int32_t id = -2;        ///< map surfel, -1: none, -2: never associated
  };
  std::vector<Partner> assoc;
  uint64_t assoc_version = ~uint64_t{0};
};

/// Splits surfels (already sorted by segment) into segments with mean times,
/// and lays out what the rounds read of them (WindowScan::placed).
void index_segments(WindowScan* w, int segments);

/// The information of a surfel pair with combined covariance sigma. Along a
/// pair's extended directions (a plane's two in-plane axes, a line's axis:
/// variance at least 3 times the smallest) where in its cell the mean lies
/// is set by where the beams fell, not by the surface, and that sampling
/// pattern moves with the sensor: summed over a tunnel's thousands of wall
/// surfels it holds the pose at "not moved". extent_weight scales the
/// information along those directions (1: sigma's inverse, MARS's
/// distribution-to-distribution distance as published; 0: plane-to-plane).
/// With `line_cross`, for a line (one extended direction) below extent_weight
/// 1, it is set to the line's second-narrowest direction scaled so that the
/// information less its outer product scales that direction by extent_weight
/// too (else zero): a line is often one ring's or one column's trace across
/// a surface, and where it lies across its axis is the trace's, a pattern
/// that moves with the sensor. Used where an axis is unlocalizable (WeakAxes)
/// only: a far pillar is a line too, and there that direction is its width
/// (the tunnel's entrance and the pillar forest, docs/simulator.md).
Eigen::Matrix3d pair_information(const Eigen::Matrix3d& sigma, double extent_weight,
                                 Eigen::Vector3d* line_cross = nullptr);

/// A term counts along a direction v when v^T A v is at least this share of
/// its trace A: a surfel's normal within acos(sqrt(0.1)) = 72 deg of v
/// (RegistrationResult::localizability).
constexpr double kStrongShare = 0.1;

/// Translation directions (map frame, unit) a registration found
/// unlocalizable (MarsConfig::drop_weak_terms). Along them only the pairs
/// that constrain them strongly count, as the localizability test counts
/// them: a tunnel's thousands of wall pairs, each a little along the axis
/// from its normal's tilt, otherwise add up to a pull towards "not moved".
struct WeakAxes {
  std::vector<Eigen::Vector3d> axes;
};

/// A pair's information where axes are unlocalizable: a line pair without
/// its second-narrowest direction (line_cross, from pair_information), then
/// without its weak share along each axis: a pair that constrains an axis by
/// less than kStrongShare of its trace gives nothing along it, a strong one
/// keeps all of its information.
Eigen::Matrix3d without_weak_share(const Eigen::Matrix3d& omega, const WeakAxes& weak,
                                   const Eigen::Vector3d& line_cross = Eigen::Vector3d::Zero());

struct RegistrationResult {
  Mat6 information = Mat6::Zero();  ///< newest scan, at its end pose: [position, rotation]
  /// Translation localizability (after X-ICP, Tuna et al., T-RO 2023): along
  /// each eigenvector of the marginal translation information (the columns,
  /// ascending), the information of the associations that constrain that
  /// direction strongly, their own principal direction within ~70 deg of it.
  /// A smooth tunnel's many surfels each add a little along its axis, from
  /// noise and the beams' ring pattern, which moves with the sensor; the
  /// eigenvalue counts that, this does not.
  Mat3 localizability_directions = Mat3::Identity();
  Vec3 localizability = Vec3::Zero();
  int rounds = 0;
  bool axis_prior_applied = false;  ///< the AxisPrior was a term of the solve
  /// The newest scan's own Gauss-Newton step from the solved end pose,
  /// [position, rotation], map frame: where its surfel pairs alone (those
  /// `information` counts) would move it. Along a direction the AxisPrior
  /// held, that is what the scans say of it (MarsOdometry reports it there).
  Eigen::Matrix<double, 6, 1> scan_step = Eigen::Matrix<double, 6, 1>::Zero();
  int associations = 0;             ///< newest scan, last round
  int newest_surfels = 0;
  double final_cost = 0.0;
};

/// Optimises control points with index >= first_free in place. With a pool,
/// the segments are associated and linearised in parallel; every sum is still
/// taken in the same order, so the result does not depend on the pool.
RegistrationResult register_window(UniformSpline* spline, const std::vector<WindowScan*>& window,
                                   const LocalSurfelMap& map, const MarsConfig& cfg, long first_free,
                                   WorkerPool* pool = nullptr, const WeakAxes& weak = {},
                                   const AxisPrior& prior = {});

}  // namespace kestrel::mars
