#include "imu_message.hpp"

#include <cmath>
#include <stdexcept>

namespace kestrel::recordings {

ImuSample to_imu_sample(const ImuMessage& m) {
  if (!m.angular_velocity.allFinite() || !m.linear_acceleration.allFinite())
    throw std::invalid_argument("IMU message with a non-finite angular velocity or linear acceleration");
  ImuSample s;
  s.t = m.stamp;
  s.angular_velocity = m.angular_velocity;
  s.specific_force = m.linear_acceleration;
  s.has_orientation = m.orientation_covariance[0] != -1.0 && all_finite(m.orientation);
  if (s.has_orientation) {
    s.orientation = m.orientation.normalized();
    const double var = std::max(m.orientation_covariance[0], m.orientation_covariance[4]);
    if (var > 0) s.orientation_std = std::sqrt(var);
  }
  return s;
}

}  // namespace kestrel::recordings
