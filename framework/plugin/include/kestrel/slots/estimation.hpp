#pragma once
#include "kestrel/plugin.hpp"

namespace kestrel {

struct EstimatorHealth {
  bool ok = true;
  double last_odometry_t = -1.0;  ///< time stamp of the last accepted odometry
  int rejected = 0;               ///< inputs rejected so far (NaN, stale, bad covariance)
  std::string reason;             ///< why not ok
};

/// Slot `estimation`: fuses odometry and IMU into the full state (paper 3.E).
class KESTREL_API Estimation : public Plugin {
 public:
  ~Estimation() override;
  /// IMU sample (orientation and specific force). Bad samples are rejected and counted.
  virtual void on_imu(const ImuSample& imu) = 0;
  /// LiDAR odometry, possibly late: applied at odom.t (so health().last_odometry_t
  /// is its stamp), not rejected for being older than the newest IMU sample.
  /// NaN in its pose or covariance: rejected and counted.
  virtual void on_odometry(const OdometryEstimate& odom) = 0;
  /// The state predicted to time t (t >= the last input's time). A vehicle
  /// at rest is estimated at rest.
  virtual VehicleState state(double t) = 0;
  virtual EstimatorHealth health() const { return {}; }
};

}  // namespace kestrel
