#pragma once
// The error-state filter's two measurements. Each corrects the error state
// with a Kalman update in Joseph form, folds it into the nominal state and
// returns the normalised innovation squared (NIS), or a negative number if
// the innovation's covariance is not positive definite (nothing changed).
#include "error_state.hpp"

namespace kestrel::eskf {

/// The LiDAR odometry's pose of base_link in the map. `cov` is in the
/// odometry's convention: [position, rotation vector], the rotation as a
/// map-frame (left) perturbation. The LiDAR map is gravity-aligned, so its
/// orientation makes roll and pitch observable, and through them the
/// accelerometer bias.
double update_pose(NominalState& x, ErrorCov& P, const Vec3& position, const Quat& orientation, const Mat6& cov);

/// The flight controller's fused attitude, of which only the tilt is used:
/// the direction of gravity in the body, two degrees of freedom. Its yaw has
/// its own reference (magnetic north, drifting) and is left alone; the yaw
/// comes from the LiDAR and the gyro. `sigma`: 1-sigma roll/pitch error.
double update_tilt(NominalState& x, ErrorCov& P, const Quat& fc_attitude, double sigma);

}  // namespace kestrel::eskf
