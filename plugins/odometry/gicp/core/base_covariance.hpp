#pragma once
// The registration's information is about the LiDAR (its origin's position,
// a rotation about it); the estimates are of base_link.
#include "degeneracy.hpp"
#include "kestrel/types.hpp"

namespace kestrel::gicp {

/// Covariance [position, rotation] of base_link, in the axes of
/// `information`, for the LiDAR at T_lidar in those axes.
inline Mat6 base_covariance(const Mat6& information, const Iso3& T_lidar, const Iso3& T_base_lidar) {
  // base = lidar + R * lever: a rotation dtheta about the LiDAR moves base_link by dtheta x (R lever).
  const Vec3 l = T_lidar.rotation() * T_base_lidar.inverse().translation();
  Mat3 hat;
  hat << 0, -l.z(), l.y(), l.z(), 0, -l.x(), -l.y(), l.x(), 0;
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 3) = -hat;
  return J * odom::covariance_from_information(information) * J.transpose();
}

}  // namespace kestrel::gicp
