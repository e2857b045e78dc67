#pragma once
// Between MAVLink's frames and Kestrel's. MAVLink: the body is FRD (forward,
// right, down) and the autopilot's local frame NED (north, east, down).
// Kestrel: base_link is FLU and the map frame has z up, its x the vehicle's
// heading at start-up (the vehicle's initial_pose() is the identity).
//
// Kestrel's attitude command (types.hpp): positive roll accelerates the
// vehicle to its left, positive pitch forward, positive yaw rate turns
// counter-clockwise seen from above. In FRD a positive roll banks right, a
// positive pitch raises the nose and a positive yaw rate turns clockwise:
// all three change sign.
#include <Eigen/Geometry>

namespace kestrel::mavlink {

/// NED <-> ENU (an involution), and FRD <-> FLU.
inline Eigen::Matrix3d ned_enu() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return m;
}
inline Eigen::Matrix3d frd_flu() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

/// A body vector (acceleration, rate) from FRD to FLU.
inline Eigen::Vector3d flu_of_frd(const Eigen::Vector3d& v) { return frd_flu() * v; }

/// The rotation FLU -> ENU of an attitude FRD -> NED.
inline Eigen::Matrix3d enu_flu_of(const Eigen::Quaterniond& q_ned_frd) {
  return ned_enu() * q_ned_frd.toRotationMatrix() * frd_flu();
}
/// The attitude FRD -> NED of a rotation FLU -> ENU.
inline Eigen::Quaterniond ned_frd_of(const Eigen::Matrix3d& r_enu_flu) {
  return Eigen::Quaterniond(ned_enu() * r_enu_flu * frd_flu()).normalized();
}

/// Heading (rad, counter-clockwise from x) of a rotation of a z-up frame.
inline double heading_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

/// The rotation FLU -> a z-up frame of Kestrel's command angles at `heading`:
/// heading about z, then pitch about the heading frame's y, then bank about x
/// (Kestrel's roll is minus the right-hand angle about FLU x).
inline Eigen::Matrix3d attitude_of_command(double heading, double roll, double pitch) {
  return (Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace kestrel::mavlink
