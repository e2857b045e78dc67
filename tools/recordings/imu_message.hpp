#pragma once
// sensor_msgs/Imu as both ROS generations define it, and the ImuSample it
// gives the odometry and the estimator.
#include <array>

#include "kestrel/types.hpp"

namespace kestrel::recordings {

struct ImuMessage {
  double stamp = 0;                       ///< header stamp, s
  Quat orientation = Quat::Identity();
  std::array<double, 9> orientation_covariance{};
  Vec3 angular_velocity = Vec3::Zero();       ///< rad/s
  Vec3 linear_acceleration = Vec3::Zero();    ///< m/s^2, the accelerometer's (specific force)
};

/// The message's rates and specific force as they are (the IMU is taken to
/// be in base_link); its orientation only where it has one: the message says
/// it has none with orientation_covariance[0] = -1 (sensor_msgs/Imu's rule),
/// and an all-zero quaternion is no attitude either. The roll/pitch accuracy
/// comes from the covariance's diagonal where that is given. Throws
/// std::invalid_argument for a non-finite rate or acceleration.
ImuSample to_imu_sample(const ImuMessage& m);

}  // namespace kestrel::recordings
