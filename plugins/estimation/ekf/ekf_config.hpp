#pragma once
// Tuning of the state estimator (paper 3.E), one comment per field. Defaults
// fit the paper's sensors: a DJI-class IMU at 50 Hz (accelerometer noise
// about 0.05 m/s^2/sqrt(Hz), fused attitude good to a few tenths of a degree)
// and 10 Hz LiDAR odometry good to 1-2 cm.

namespace kestrel::ekf {

enum class YawOffsetMode {
  Estimate,  ///< learn map_yaw - imu_yaw from odometry orientations (starts at yaw_offset)
  Fixed,     ///< use yaw_offset as given
};

struct EkfConfig {
  double jerk_noise = 3.0;            ///< (m/s^3)/sqrt(Hz): white-jerk process noise of the acceleration
  double accel_bias_walk = 0.003;     ///< (m/s^2)/sqrt(s): random walk of the accelerometer bias
  double accel_noise = 0.35;          ///< m/s^2: 1-sigma noise of one specific-force sample, per axis
  double tilt_noise = 0.005;          ///< rad: 1-sigma roll/pitch error of the IMU attitude (leaks g into x, y)
  double odom_position_noise = 0.02;  ///< m: 1-sigma odometry position noise when its covariance is not used
  bool use_odometry_covariance = true;  ///< take the position noise from the odometry's covariance
  /// m: lower bound of the odometry's position 1-sigma along any direction when its covariance is
  /// used. Scan registration reports the inverse Hessian of thousands of surfel residuals as if
  /// they were independent: sub-millimetre, while the pose is really off by several millimetres
  /// (map and surfel errors it cannot see). Trusted as is, each pose pins the position and the
  /// velocity becomes the 10 Hz difference of the poses, noise the controller then chases.
  double odom_position_floor = 0.01;
  double init_position_sigma = 0.05;  ///< m: initial uncertainty beyond the first odometry's own
  double init_velocity_sigma = 0.2;   ///< m/s: initial velocity uncertainty (the filter starts at rest)
  double init_accel_sigma = 0.5;      ///< m/s^2: initial acceleration uncertainty
  double init_bias_sigma = 0.1;       ///< m/s^2: initial accelerometer-bias uncertainty
  double history_length = 1.0;        ///< s: inputs kept for re-applying late odometry; older ones are rejected
  double odom_timeout = 0.5;          ///< s: odometry gap beyond which the health is not ok
  double imu_timeout = 0.2;           ///< s: IMU gap beyond which the health is not ok
  double max_future = 0.2;            ///< s: inputs stamped further than this past "now" are rejected
  double gravity = 9.81;              ///< m/s^2: removed from the rotated specific force
  YawOffsetMode yaw_offset_mode = YawOffsetMode::Estimate;
  double yaw_offset = 0.0;            ///< rad: map yaw minus IMU yaw (fixed value, or the initial guess)
  double yaw_offset_walk = 0.002;     ///< rad/sqrt(s): drift rate of the IMU's yaw reference
  double imu_yaw_noise = 0.005;       ///< rad: 1-sigma yaw noise of one IMU attitude sample

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

}  // namespace kestrel::ekf
