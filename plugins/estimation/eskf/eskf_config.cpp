#include <cmath>
#include <stdexcept>
#include <string>

#include "eskf_config.hpp"

namespace kestrel::eskf {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("eskf: ") + what);
}
bool nonneg(double x) { return std::isfinite(x) && x >= 0.0; }
bool positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

void EskfConfig::validate() const {
  require(positive(accel_noise), "accel_noise must be > 0");
  require(positive(gyro_noise), "gyro_noise must be > 0");
  require(nonneg(accel_bias_walk), "accel_bias_walk must be >= 0");
  require(nonneg(gyro_bias_walk), "gyro_bias_walk must be >= 0");
  require(positive(attitude_noise), "attitude_noise must be > 0");
  require(nonneg(attitude_correlation), "attitude_correlation must be >= 0 s");
  require(positive(odom_position_noise), "odom_position_noise must be > 0");
  require(positive(odom_rotation_noise), "odom_rotation_noise must be > 0");
  require(nonneg(odom_position_floor), "odom_position_floor must be >= 0");
  require(nonneg(odom_rotation_floor), "odom_rotation_floor must be >= 0");
  require(positive(init_velocity_sigma), "init_velocity_sigma must be > 0");
  require(nonneg(init_attitude_sigma), "init_attitude_sigma must be >= 0");
  require(positive(init_accel_bias_sigma), "init_accel_bias_sigma must be > 0");
  require(positive(init_gyro_bias_sigma), "init_gyro_bias_sigma must be > 0");
  require(positive(history_length), "history_length must be > 0 s");
  require(positive(odom_timeout), "odom_timeout must be > 0 s");
  require(positive(imu_timeout), "imu_timeout must be > 0 s");
  require(nonneg(max_future), "max_future must be >= 0 s");
  require(positive(gravity), "gravity must be > 0");
}

}  // namespace kestrel::eskf
