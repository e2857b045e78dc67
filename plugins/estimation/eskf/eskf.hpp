#pragma once
// The error-state EKF (issue 29): the IMU drives the prediction of position,
// velocity and attitude with accelerometer and gyro biases; the LiDAR
// odometry's full pose corrects it at 10 Hz, orientation included, so that
// roll and pitch come from the gravity-aligned map; the flight controller's
// fused attitude is one more tilt measurement, with its own honest noise.
// It runs on a bare IMU too (no fused attitude: the LiDAR alone aligns it).
//
// Late odometry is applied at its own time stamp: the inputs of the last
// history_length seconds are re-applied after it (ReplayHistory).
//
// Plain class: no plugin machinery, no clock. "now" is passed in where needed.
#include <limits>
#include <string>

#include "error_state.hpp"
#include "eskf_config.hpp"
#include "filter_health.hpp"
#include "kestrel/types.hpp"
#include "replay_history.hpp"

namespace kestrel::eskf {

using estimation::InputResult;
using EskfHealth = estimation::FilterHealth;

/// Normalised innovations of the entries that left the history (their final values).
struct InnovationStats {
  long count = 0;
  double sum = 0.0;
  double mean() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }
};

struct EskfCounters {
  long imu_accepted = 0, odometry_accepted = 0;
  long imu_rejected = 0, odometry_rejected = 0;
  long late_inputs = 0;  ///< inputs inserted before the newest one
  long reapplied = 0;    ///< inputs re-applied because of late ones
  InnovationStats odometry_nis;  ///< 6 degrees of freedom each
  InnovationStats tilt_nis;      ///< 2 degrees of freedom each
};

class Eskf {
 public:
  /// Throws std::invalid_argument for a bad configuration.
  explicit Eskf(const EskfConfig& config = {});

  /// One IMU sample. `now` (the clock, if known) guards against stamps from the future.
  InputResult add_imu(const ImuSample& imu, double now = std::numeric_limits<double>::quiet_NaN());
  /// One odometry pose, applied at odom.t however late it arrives (within the history).
  InputResult add_odometry(const OdometryEstimate& odom, double now = std::numeric_limits<double>::quiet_NaN());

  /// The state predicted to time t from the newest filter state at or before
  /// t. valid = false before the first odometry, for a non-finite t, or for a
  /// t older than the history.
  VehicleState state(double t) const;

  /// The newest filter state and its error covariance (for logs and tests).
  bool initialized() const { return newest().initialized; }
  const NominalState& nominal() const { return newest().x; }
  const ErrorCov& covariance() const { return newest().P; }
  double time() const { return newest().t; }
  /// The NIS of the newest odometry update (-1 before the first).
  double last_odometry_nis() const { return newest().odometry_nis; }

  EskfHealth health(double now) const;
  const EskfCounters& counters() const { return counters_; }
  const std::string& last_rejection() const { return last_rejection_; }
  const EskfConfig& config() const { return config_; }

 private:
  struct Filter {
    bool initialized = false;
    double t = -std::numeric_limits<double>::infinity();
    NominalState x;
    ErrorCov P = ErrorCov::Identity();
    bool have_imu = false;
    ImuInput held;                 ///< the newest IMU reading, held until the next
    double held_t = 0.0;           ///< its time stamp
    double odometry_nis = -1.0;    ///< of the update in this entry, if it was one
    double tilt_nis = -1.0;
  };
  struct Input {
    bool is_imu = true;
    ImuInput imu;
    bool has_attitude = false;
    Quat attitude = Quat::Identity();
    double attitude_sigma = 0.0;
    Vec3 position = Vec3::Zero();
    Quat orientation = Quat::Identity();
    Mat6 cov = Mat6::Identity();
  };

  InputResult reject(const std::string& reason, bool imu);
  std::string check_time(double t, double now) const;
  void insert(double t, Input in);
  void apply(const Input& in, double t, Filter& f) const;
  void initialize(Filter& f, const Input& odom, double t) const;
  double tilt_variance(const Input& in, double dt) const;
  const Filter& newest() const { return history_.newest(); }

  EskfConfig config_;
  ProcessNoise noise_;
  estimation::ReplayHistory<Filter, Input> history_;
  estimation::InputTimes times_;
  std::string last_rejection_;
  EskfCounters counters_;
};

}  // namespace kestrel::eskf
