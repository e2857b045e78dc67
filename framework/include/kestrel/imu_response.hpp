#pragma once
// Does the estimate follow the IMU? The twin of command_response.hpp on the
// measured acceleration instead of the commanded one: over a sliding
// window, the accelerometer's specific force turned into the map frame
// (gravity has no horizontal part) and integrated must equal the change of
// the estimated horizontal velocity.
//
// It sees what the commands cannot. A vehicle that coasts on while its
// odometry holds a pose commands little (the estimate says it stands where
// it should), so the command check, whose limit must cover drag and wind,
// stays quiet; the accelerometer says the vehicle never braked.
//
// The attitude that turns the IMU into the map is the crux:
// - not the estimate's at each sample: an odometry that holds a pose holds
//   its orientation too, and the estimate stays level while the vehicle
//   tilts to chase its plan;
// - not the flight controller's fused attitude: a complementary filter
//   leans towards a sustained acceleration (it takes the specific force for
//   gravity), so it hides just what is measured here (tried on the
//   simulator's Mahony filter: 1.15 of a true 1.61 m/s, and 0.67 m/s in a
//   nominal acceleration).
// It is the estimate's attitude at the start of the window, carried forward
// with the gyro alone.
//
// Two biases remain, and they look like a loose estimate: the
// accelerometer's (0.15 m/s^2 in the attitude probe: 0.6 m/s over 4 s) and
// the gyro's, which tilts the carried attitude (0.01 rad/s: 0.8 m/s over
// 4 s). They are learnt (imu_bias_filter.hpp) from the windows that agree
// with the estimate, on the ground before take-off among them, and taken out.
// (Tried first: a low-pass of the difference in the heading frame. A turn
// on the spot moves a body-fixed bias through the window faster than any
// such low-pass follows: three false alarms in five flights of the probe.)
// What remains is the estimate's tilt error at the window's start, g
// sin(error): 0.34 m/s over 2 s at 1 degree, twice that over 4 s (a false
// alarm in 15 probe flights with 4 s). A loose estimate is fast: an odometry
// that sticks stops the estimate within a second, and the 2 s window sees it
// as well. A slow slip, under the limit in every window, is the second
// statistic's (imu_drift.hpp): the sum of consecutive windows.
#include <deque>
#include <optional>

#include "kestrel/imu_bias_filter.hpp"
#include "kestrel/imu_drift.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

class ImuResponseMonitor {
 public:
  /// window: s over which the IMU's and the estimate's velocity changes are
  /// compared; 0 disables the monitor. A window whose difference (less the
  /// biases' share) reaches learn_below (m/s, the check's limit) is never
  /// learnt from. drift_windows: consecutive windows summed by the slow-slip
  /// statistic (imu_drift.hpp; 0: none).
  explicit ImuResponseMonitor(double window, double learn_below = 1.0, int drift_windows = 0)
      : window_(window), learn_below_(learn_below), drift_(window > 0 ? drift_windows : 0) {}

  /// A valid IMU sample: its acceleration and rate act until the next one.
  void imu(const ImuSample& s);
  /// A control step: the estimate at t. Judged in the air only
  /// (`airborne`); on the ground the windows still teach the biases.
  void estimate(double t, const VehicleState& est, bool airborne);
  /// |IMU's velocity change - estimate's - the biases' share| over the last
  /// window, m/s (x, y); 0 until a whole window is in, and on the ground.
  double discrepancy() const { return discrepancy_; }
  /// What the biases' uncertainty adds to a limit (2 sigma of their share,
  /// m/s): large until the filter has learnt them.
  double margin() const { return margin_; }
  /// How much faster the vehicle moves than estimated (map x, y), by the IMU.
  const Eigen::Vector2d& velocity_error() const { return error_; }
  double window() const { return window_; }
  /// Whether the last control step was judged (a whole window in the air,
  /// the IMU current): velocity_error() means something.
  bool complete() const { return complete_; }
  /// The biases learnt so far.
  const ImuBiasFilter& biases() const { return biases_; }
  /// The slow-slip statistic over the last span of consecutive windows.
  const ImuDrift& drift() const { return drift_; }

 private:
  struct Estimate {
    double t;
    Quat attitude;             ///< body -> map
    Eigen::Vector2d velocity;  ///< map x, y
  };
  struct Motion {
    double t;
    Vec3 specific_force;    ///< body
    Vec3 angular_velocity;  ///< body
  };
  void reset();
  /// Offers the window [start, t] to the bias filter (see the .cpp for when it is taken).
  void learn(double t, double start, const Eigen::Vector2d& raw, const ImuBiasFilter::Regressor& H, double error);

  /// s: the longest a sample is taken to hold (5 periods of a 50 Hz IMU)
  static constexpr double kMaxGap = 0.1;
  double window_;
  double learn_below_;
  std::deque<Estimate> estimates_;
  std::deque<Motion> imu_;
  struct Window {
    double t;
    Eigen::Vector2d raw;
    ImuBiasFilter::Regressor H;
  };
  ImuBiasFilter biases_;
  ImuDrift drift_;
  double last_window_end_ = -1e9;  ///< of the last window offered to the filter (they must not overlap)
  std::optional<Window> pending_;  ///< offered, learnt once the next one agrees too
  double discrepancy_ = 0.0, margin_ = 0.0;
  bool complete_ = false;
  Eigen::Vector2d error_ = Eigen::Vector2d::Zero();
};

}  // namespace kestrel
