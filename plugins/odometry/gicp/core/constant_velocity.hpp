#pragma once
// The baseline's motion model: the LiDAR turns at a constant rate about its
// own axes and moves at a constant velocity in the map. Exact for a straight
// flight while yawing, first order for anything else. One trajectory serves
// both the prediction of a sweep's end pose and its deskewing, so the two
// never disagree.
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::gicp {

class ConstantVelocity {
 public:
  /// Standing at T since forever (no motion known yet).
  static ConstantVelocity still(double t, const Iso3& T);
  /// The motion through T0 at t0 and T1 at t1 (t1 > t0), extrapolated past t1.
  static ConstantVelocity through(double t0, const Iso3& T0, double t1, const Iso3& T1);

  /// The LiDAR pose at time t.
  Iso3 at(double t) const;
  /// The sweep's points moved to the LiDAR frame at t_end (scan.end_time()).
  std::vector<Vec3f> deskew(const Scan& scan, double t_end) const;

 private:
  double t_ref_ = 0;
  Iso3 T_ref_ = Iso3::Identity();
  Vec3 w_ = Vec3::Zero();  ///< rad/s, in the LiDAR frame
  Vec3 v_ = Vec3::Zero();  ///< m/s, in the map frame
};

}  // namespace kestrel::gicp
