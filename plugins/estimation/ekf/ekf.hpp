#pragma once
// The paper's state estimator (3.E): an extended Kalman filter in the manner
// of robot_localization that fuses LiDAR-odometry positions (10 Hz, late by
// the odometry's processing time), the IMU's attitude (rotated into the map
// frame) and the IMU's linear acceleration (specific force rotated into the
// map, gravity removed) into position, velocity and acceleration at the
// control rate.
//
// Late measurements: every accepted input is kept for history_length seconds
// together with the filter state after it. An input older than the newest is
// inserted at its own time stamp, the state before it restored, and all later
// inputs re-applied, so the result equals applying everything in time order.
//
// Plain class: no plugin machinery, no clock. "now" is passed in where needed.
#include <deque>
#include <limits>
#include <string>

#include "ekf_config.hpp"
#include "filter_health.hpp"
#include "kestrel/types.hpp"
#include "motion_model.hpp"
#include "yaw_offset.hpp"

namespace kestrel::ekf {

using estimation::InputResult;
using EkfHealth = estimation::FilterHealth;

struct EkfCounters {
  long imu_accepted = 0, odometry_accepted = 0;
  long imu_rejected = 0, odometry_rejected = 0;
  long late_inputs = 0;  ///< inputs inserted before the newest one
  long reapplied = 0;    ///< inputs re-applied because of late ones
};

class Ekf {
 public:
  /// Throws std::invalid_argument for a bad configuration.
  explicit Ekf(const EkfConfig& config = {});

  /// One IMU sample. `now` (the clock, if known) guards against stamps from the future.
  InputResult add_imu(const ImuSample& imu, double now = std::numeric_limits<double>::quiet_NaN());
  /// One odometry pose, applied at odom.t however late it arrives (within the history).
  InputResult add_odometry(const OdometryEstimate& odom, double now = std::numeric_limits<double>::quiet_NaN());

  /// The state predicted to time t from the newest filter state at or before t.
  /// valid = false before the first odometry, for a non-finite t, or for a t
  /// older than the history.
  VehicleState state(double t) const;
  /// 1-sigma of position and velocity at the newest input (for logs and tests).
  Vec3 position_sigma() const;
  Vec3 velocity_sigma() const;
  /// The accelerometer bias estimate (body frame).
  Vec3 accel_bias() const;
  /// map_yaw - imu_yaw in use at the newest input.
  const YawOffset& yaw_offset() const;

  /// ok = initialised and odometry no older than odom_timeout at `now`.
  EkfHealth health(double now) const;
  const EkfCounters& counters() const { return counters_; }
  const std::string& last_rejection() const { return last_rejection_; }
  const EkfConfig& config() const { return config_; }

 private:
  struct Filter {
    bool initialized = false;
    double t = -std::numeric_limits<double>::infinity();
    StateVec x = StateVec::Zero();
    StateCov P = StateCov::Identity();
    YawOffset yaw;
  };
  struct Odometry {
    Vec3 position;
    Quat orientation;
    Mat3 position_cov;
    double yaw_var = 0.0;
  };
  struct Entry {
    double t = 0.0;
    bool is_imu = true;
    ImuSample imu;
    Odometry odom;
    Filter after;  // the filter once this entry is applied
  };

  InputResult reject(const std::string& reason, bool imu);
  std::string check_time(double t, double now) const;
  void insert(Entry e);
  void apply(const Entry& e, Filter& f, const ImuSample* last_imu) const;
  void initialize(Filter& f, const Odometry& o) const;
  void update_acceleration(Filter& f, const ImuSample& imu) const;
  void update_position(Filter& f, const Odometry& o) const;
  void prune();
  const Filter& newest() const { return history_.empty() ? base_ : history_.back().after; }
  const ImuSample* imu_at_or_before(double t) const;

  EkfConfig config_;
  std::deque<Entry> history_;  // sorted by t
  Filter base_;                // the filter before history_.front()
  bool have_base_imu_ = false;
  ImuSample base_imu_;         // the newest IMU sample pruned from the history
  double newest_t_ = -std::numeric_limits<double>::infinity();
  estimation::InputTimes times_;
  std::string last_rejection_;
  EkfCounters counters_;
};

}  // namespace kestrel::ekf
