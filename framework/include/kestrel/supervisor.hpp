#pragma once
// The safety supervisor (DESIGN.md, Safety): watchdogs on every input stream
// (age and NaN/Inf) and the escalation hold -> land -> disarm. Every change of
// mode is an event with its cause, for the log and the report.
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "kestrel/command_response.hpp"
#include "kestrel/imu_response.hpp"
#include "kestrel/params.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

enum class SafetyMode { Nominal, Hold, Land, Disarm };
const char* to_string(SafetyMode m);

struct SafetyEvent {
  double t = 0;
  SafetyMode from = SafetyMode::Nominal, to = SafetyMode::Nominal;
  std::string cause;
};

/// Faults the supervisor knows, each with the least action that keeps the vehicle safe.
enum class Fault {
  ImuStale,         ///< no valid IMU: no attitude -> land at once
  OdometryStale,    ///< no valid odometry: the estimator only predicts -> hold, then land
  EstimatorStale,   ///< no valid state -> land
  EstimatorUnhealthy,  ///< the estimator reports a fault of its own (e.g. an odometry gap) -> hold
  PlannerFailing,   ///< consecutive failed plans -> hold while it keeps trying
  PluginThrew,      ///< a plugin threw during a step -> hold
  Geofence,         ///< outside the geofence or above max altitude -> hold
  OdometryJump,     ///< the odometry jumped implausibly -> hold
  OdometryDegenerate,  ///< the scans have not constrained every direction for a long while: drifting -> hold, then land
  EstimateUnresponsive,  ///< the estimate does not follow the commanded tilt (command_response.hpp) or the IMU (imu_response.hpp): it has come loose -> land
  TrackingError,    ///< the estimate is farther than max_tracking_error from the planned path -> hold (then replan)
  HardwareError,    ///< the hardware plugin threw (its link failed) -> land
  LoopStalled,      ///< the watchdog saw the loop stop stepping and handed the vehicle to the hardware's failsafe -> land
  AutopilotLink,    ///< the flight controller's heartbeats stopped (FlightControllerStatus::link_ok) -> land
};
const char* to_string(Fault f);

class Supervisor {
 public:
  /// `p` holds the keys of supervisor_schema() (config.hpp).
  explicit Supervisor(const Params& p);

  void imu(double t, bool valid);
  /// A valid IMU sample, for the IMU-response check (ImuResponseMonitor).
  void imu_motion(const ImuSample& s) { imu_response_.imu(s); }
  /// `degenerate`: the odometry says its scans leave a direction unconstrained.
  /// `position_sd`: the sd of its reported position along its weakest
  /// direction (m; NaN when it reports none), which `degenerate_sd` judges.
  void odometry(double t, bool valid, bool degenerate = false,
                double position_sd = std::numeric_limits<double>::quiet_NaN());
  void estimator(double t, bool valid);
  void plan(double t, bool usable);
  /// The command of a control step and the estimate it came from: the
  /// estimate must follow the commanded tilt (CommandResponseMonitor) and
  /// the measured acceleration (ImuResponseMonitor).
  void control(double t, const AttitudeCommand& cmd, const VehicleState& estimate, bool airborne);
  /// The estimate's distance to the path it follows (0 when it follows none).
  void tracking(double t, double distance);
  /// How much faster the vehicle moves than estimated (x, y), as the last
  /// control step measured it: by the check that tripped; without a trip by
  /// the IMU when its check judged (it needs no drag model), else by the commands.
  const Eigen::Vector2d& velocity_error() const { return velocity_error_; }
  /// The largest discrepancies of the two response checks so far (m/s),
  /// for the summary: how close a flight came to their limits (the IMU's
  /// less its margin for the biases' uncertainty, as it is judged).
  double max_command_response() const { return max_command_response_; }
  double max_imu_response() const { return max_imu_response_; }
  /// Largest slow-slip statistic (less its margin) of the flight, m/s.
  double max_imu_drift() const { return max_imu_drift_; }
  /// A fault raised from outside (a plugin threw, a jump detected); `detail` goes into the cause.
  void raise(double t, Fault f, const std::string& detail);
  /// Clears a raised fault (e.g. the plugin stepped fine again).
  void clear(Fault f);

  /// Arms the watchdogs early (the state became valid before startup_grace ran out).
  void arm(double t);
  bool armed() const { return armed_; }
  /// The vehicle is descending to land (a land task or the operator's land):
  /// until it is no longer, the geofence's floor is not judged. The ground ends
  /// a landing, not the floor of a map whose height has drifted (a hold there
  /// would hover the vehicle a metre up instead of putting it down).
  void landing(bool on) { landing_ = on; }
  /// Evaluates the watchdogs at time t and escalates; `landed` tells that the
  /// vehicle is on the ground (landing done -> disarm).
  SafetyMode update(double t, const Vec3& position, bool landed);

  SafetyMode mode() const { return mode_; }
  const std::vector<SafetyEvent>& events() const { return events_; }
  /// Events since the last call (for the recorder).
  std::vector<SafetyEvent> take_new_events();
  /// The operator or mission ends the flight: land now.
  void request_land(double t, const std::string& cause);
  bool active(Fault f) const { return active_.count(f) != 0; }
  /// "<fault>: <detail>" of an active fault, as a failsafe event names it (the fault's name alone if inactive).
  std::string cause_of(Fault f) const;
  /// The geofence (supervisor.geofence_min / geofence_max): also the planner's bounds and the operator's goal check.
  const Box& geofence() const { return geofence_; }
  /// The planner's bounds: the geofence shrunk by geofence_margin, with its floor raised to min_plan_altitude
  /// above the start, since the LiDAR never sees below the ground and unseen space
  /// is planned through as free. The floor never rises above `from` (the plan's
  /// start), so a vehicle pushed low can still plan its way up.
  Box planning_bounds(const Vec3& from) const;

 private:
  void set_mode(double t, SafetyMode m, const std::string& cause);
  void set_fault(double t, Fault f, bool on, const std::string& detail);

  double startup_grace_;
  bool armed_ = false;
  double armed_at_ = 0;
  double imu_timeout_, odom_timeout_, est_timeout_, hold_timeout_, land_timeout_, degenerate_timeout_;
  CommandResponseMonitor response_;
  double response_limit_;
  ImuResponseMonitor imu_response_;
  double imu_response_limit_;
  double imu_drift_limit_;
  double max_command_response_ = 0.0, max_imu_response_ = 0.0, max_imu_drift_ = 0.0;
  Eigen::Vector2d velocity_error_ = Eigen::Vector2d::Zero();
  double max_tracking_error_;
  double off_path_since_ = -1;  ///< start of the current stretch off the planned path (-1: on it)
  bool landing_ = false;                    ///< landing(): the geofence's floor is not judged
  bool terminate_on_land_timeout_ = false;  ///< land_timeout_action: terminate
  bool land_timeout_noted_ = false;         ///< the overlong landing has been logged
  double land_speed_ = 0.5;                 ///< m/s, the landing's open-loop descent rate
  double land_start_height_ = std::numeric_limits<double>::quiet_NaN();  ///< above the take-off point
  int planner_failures_limit_;
  Box geofence_;
  double max_alt_, min_plan_alt_, fence_margin_;
  double last_imu_ = -1, last_odom_ = -1, last_est_ = -1;
  double degenerate_since_ = -1;  ///< start of the current run of degenerate odometry (-1: none)
  double degenerate_sd_ = 0.0;    ///< m: a degenerate sweep within it still localizes (0: none does)
  double unlocalized_ = 0.0;      ///< s of the run until its last sweep that were not localized
  double last_degenerate_ = -1;   ///< time of the run's last sweep (-1: none)
  bool last_localized_ = false;   ///< that sweep's position sd was within degenerate_sd
  int plan_failures_ = 0;
  double start_alt_ = std::numeric_limits<double>::quiet_NaN();
  std::map<Fault, std::string> active_;  ///< fault -> cause text
  SafetyMode mode_ = SafetyMode::Nominal;
  double mode_since_ = 0;
  double fault_since_ = -1;  ///< first time any fault was active in the current episode
  std::vector<SafetyEvent> events_;
  size_t reported_ = 0;
};

}  // namespace kestrel
