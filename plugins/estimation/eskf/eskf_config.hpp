#pragma once
// Tuning of the error-state EKF, one comment per field. The defaults fit a
// flight controller's IMU on a small multirotor: MEMS noise plus the frame's
// vibration, biases that wander over minutes, and a fused attitude good to
// 1-2 degrees in manoeuvres (issue 29), corrected by 10 Hz LiDAR odometry.

namespace kestrel::eskf {

struct EskfConfig {
  // The IMU as the prediction's input (continuous-time densities).
  /// m/s^2/sqrt(Hz): accelerometer white noise, vibration included. 0.05 is 0.35 m/s^2 per 50 Hz
  /// sample, what the paper's EKF assumes of one specific-force sample (its accel_noise).
  double accel_noise = 0.05;
  double gyro_noise = 0.005;       ///< rad/s/sqrt(Hz): gyro white noise
  double accel_bias_walk = 0.005;  ///< m/s^3/sqrt(Hz): random walk of the accelerometer bias
  double gyro_bias_walk = 0.0005;  ///< rad/s^2/sqrt(Hz): random walk of the gyro bias

  // The flight controller's fused attitude as a roll/pitch measurement.
  bool use_attitude = true;         ///< fuse the FC attitude's tilt (it is never taken as the truth)
  /// rad: roll/pitch 1-sigma of the FC attitude when a sample does not report its own accuracy.
  double attitude_noise = 0.035;
  /// s: correlation time of the FC attitude's error. The error of a fused attitude is not white: it
  /// follows the FC's own filter. Fusing every 50 Hz sample as independent would count one error
  /// 25-50 times over, so each sample's variance is inflated to carry 1/(2 tau) of a sample per second.
  double attitude_correlation = 1.0;

  // The odometry's pose (position and orientation in the map).
  bool use_odometry_covariance = true;  ///< take the pose noise from the odometry's covariance
  double odom_position_noise = 0.02;    ///< m: position 1-sigma when the covariance is not used
  double odom_rotation_noise = 0.005;   ///< rad: rotation 1-sigma when the covariance is not used
  /// m, rad: lower bounds of the odometry's 1-sigma along any direction when its covariance is used.
  /// Scan registration counts thousands of correlated surfel residuals; a pose trusted to a
  /// millimetre would make the velocity the 10 Hz difference of the poses, noise the MPC chases.
  double odom_position_floor = 0.01;
  double odom_rotation_floor = 0.002;

  // The start: at the first odometry pose, at rest.
  double init_velocity_sigma = 0.2;      ///< m/s
  double init_attitude_sigma = 0.01;     ///< rad: added to the first pose's own rotation uncertainty
  double init_accel_bias_sigma = 0.1;    ///< m/s^2
  double init_gyro_bias_sigma = 0.01;    ///< rad/s

  double history_length = 1.0;  ///< s: inputs kept for re-applying late odometry; older ones are rejected
  double odom_timeout = 0.5;    ///< s: odometry gap beyond which the health is not ok
  double imu_timeout = 0.2;     ///< s: IMU gap beyond which the health is not ok
  double max_future = 0.2;      ///< s: inputs stamped further than this past "now" are rejected
  double gravity = 9.81;        ///< m/s^2

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

}  // namespace kestrel::eskf
