#pragma once
// The simulator's truth, for evaluation and for the ground_truth odometry only.
// No other plugin can reach it: the executive hands it out by descriptor flag.
#include <limits>

#include "kestrel/types.hpp"

namespace kestrel {

struct TruthState {
  double t = 0.0;
  Pose pose;                         ///< base_link in map
  Vec3 velocity = Vec3::Zero();      ///< map frame
  Vec3 acceleration = Vec3::Zero();  ///< map frame
  Vec3 angular_velocity = Vec3::Zero();  ///< body frame
};

class GroundTruthSource {
 public:
  virtual ~GroundTruthSource() = default;
  /// The true state now.
  virtual TruthState truth() const = 0;
  /// The true state at a past time t (interpolated; the last few seconds are kept).
  virtual TruthState truth_at(double t) const = 0;
  /// Distance from the vehicle's body surface to the nearest geometry (static or actor).
  virtual double clearance() const = 0;
  /// Number of distinct collisions of the vehicle body so far.
  virtual int collisions() const = 0;
  /// Distance from p (map frame) to the nearest true surface now, ground and
  /// actors included, searched within `within` (farther: `within`). NaN
  /// where the source has no geometry (a recording's truth). For judging
  /// the obstacle map (its phantom voxels), never for flying.
  virtual double distance_to_geometry(const Vec3& p, double within) const {
    (void)p;
    (void)within;
    return std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace kestrel
