#pragma once
// The error-state Kalman filter's state and its IMU-driven prediction
// (Sola, "Quaternion kinematics for the error-state Kalman filter", 2017,
// sections 5.3-5.4, with the attitude error local to the body).
//
// Nominal state: position p and velocity v of base_link in the map, its
// attitude q (body -> map), accelerometer bias b_a and gyro bias b_g (body).
// Error state (15): dp, dv, dtheta, db_a, db_g with q_true = q (x) Exp(dtheta).
// The IMU is the prediction's input, not a measurement:
//   p' = v,  v' = R (f - b_a) + g,  q' = q (x) (w - b_g) / 2.
#include <Eigen/Core>

#include "kestrel/types.hpp"

namespace kestrel::eskf {

constexpr int kErrorDim = 15;
using ErrorVec = Eigen::Matrix<double, kErrorDim, 1>;
using ErrorCov = Eigen::Matrix<double, kErrorDim, kErrorDim>;

/// First index of each 3-vector block of the error state.
enum ErrorIndex : int { kPos = 0, kVel = 3, kAtt = 6, kAccBias = 9, kGyroBias = 12 };

struct NominalState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 accel_bias = Vec3::Zero();
  Vec3 gyro_bias = Vec3::Zero();
};

/// The IMU's reading over one prediction step (held, or averaged over the step).
struct ImuInput {
  Vec3 specific_force = Vec3::Zero();    ///< body, m/s^2
  Vec3 angular_velocity = Vec3::Zero();  ///< body, rad/s
};

/// Continuous-time noise densities of the prediction.
struct ProcessNoise {
  double accel = 0.1, gyro = 0.005, accel_bias_walk = 0.005, gyro_bias_walk = 0.0005;
};

/// SO(3) exponential of a rotation vector, and its logarithm.
Quat exp_rotation(const Vec3& w);
Vec3 log_rotation(const Quat& q);
/// The skew-symmetric matrix [v]x (cross product v x .).
Mat3 skew(const Vec3& v);

/// The map-frame acceleration the IMU reading implies for the state.
Vec3 acceleration(const NominalState& x, const ImuInput& u, double gravity);

/// The nominal state dt later under input u (exact rotation, constant acceleration).
NominalState propagate_mean(const NominalState& x, const ImuInput& u, double dt, double gravity);

/// x and P propagated by dt >= 0 (error-state transition linearised at the prior x).
void propagate(NominalState& x, ErrorCov& P, const ImuInput& u, double dt, double gravity,
               const ProcessNoise& q);

/// Folds an estimated error dx into x and resets it to zero, moving P into
/// the new attitude's tangent space (Sola eq. 287).
void inject(NominalState& x, ErrorCov& P, const ErrorVec& dx);

}  // namespace kestrel::eskf
