#pragma once
// What every estimation core reports of its inputs and its health, and the
// one rule for the latter: initialised by an odometry, no odometry or IMU gap
// beyond its timeout at `now`.
#include <limits>
#include <string>

namespace kestrel::estimation {

/// Outcome of one input: accepted, or rejected with the reason.
struct InputResult {
  bool accepted = true;
  std::string reason;
};

struct FilterHealth {
  bool ok = false;
  double last_odometry_t = -1.0;  ///< stamp of the newest accepted odometry, -1 if none
  int rejected = 0;
  std::string reason;  ///< why not ok
};

/// The newest input times a filter has accepted, and its rejections.
struct InputTimes {
  bool have_odometry = false;
  double last_odometry_t = -1.0;
  double last_imu_t = -std::numeric_limits<double>::infinity();
  int rejected = 0;
};

/// The health at `now`: not ok before the first odometry, after an odometry gap
/// longer than odom_timeout, or an IMU gap longer than imu_timeout.
FilterHealth gap_health(const InputTimes& in, double now, double odom_timeout, double imu_timeout);

}  // namespace kestrel::estimation
