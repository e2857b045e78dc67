#include "filter_health.hpp"

#include <cmath>
#include <cstdio>

namespace kestrel::estimation {

FilterHealth gap_health(const InputTimes& in, double now, double odom_timeout, double imu_timeout) {
  FilterHealth h;
  h.rejected = in.rejected;
  h.last_odometry_t = in.have_odometry ? in.last_odometry_t : -1.0;
  char buf[200];
  if (!in.have_odometry) {
    h.reason = "no odometry yet: the filter is not initialised";
  } else if (now - in.last_odometry_t > odom_timeout) {
    std::snprintf(buf, sizeof buf,
                  "odometry gap: the last odometry is %.2f s old (timeout %.2f s); predicting from the IMU",
                  now - in.last_odometry_t, odom_timeout);
    h.reason = buf;
  } else if (now - in.last_imu_t > imu_timeout) {
    if (std::isfinite(in.last_imu_t)) {
      std::snprintf(buf, sizeof buf, "IMU gap: the last IMU sample is %.2f s old (timeout %.2f s)",
                    now - in.last_imu_t, imu_timeout);
      h.reason = buf;
    } else {
      h.reason = "no IMU sample yet";
    }
  } else {
    h.ok = true;
  }
  return h;
}

}  // namespace kestrel::estimation
