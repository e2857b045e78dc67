#include "kestrel/supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace kestrel {

const char* to_string(SafetyMode m) {
  switch (m) {
    case SafetyMode::Nominal: return "nominal";
    case SafetyMode::Hold: return "hold";
    case SafetyMode::Land: return "land";
    case SafetyMode::Disarm: return "disarm";
  }
  return "?";
}

const char* to_string(Fault f) {
  switch (f) {
    case Fault::ImuStale: return "imu_stale";
    case Fault::OdometryStale: return "odometry_stale";
    case Fault::EstimatorStale: return "estimator_stale";
    case Fault::EstimatorUnhealthy: return "estimator_unhealthy";
    case Fault::PlannerFailing: return "planner_failing";
    case Fault::PluginThrew: return "plugin_threw";
    case Fault::Geofence: return "geofence";
    case Fault::OdometryJump: return "odometry_jump";
    case Fault::OdometryDegenerate: return "odometry_degenerate";
    case Fault::EstimateUnresponsive: return "estimate_unresponsive";
    case Fault::TrackingError: return "tracking_error";
    case Fault::HardwareError: return "hardware_error";
    case Fault::LoopStalled: return "loop_stalled";
    case Fault::AutopilotLink: return "autopilot_link";
  }
  return "?";
}

namespace {
// The least safe mode each fault requires.
SafetyMode required_mode(Fault f) {
  switch (f) {
    case Fault::ImuStale:
    case Fault::HardwareError:
    case Fault::LoopStalled:  // the hardware flies its own landing: the executive follows it down
    // Whatever half of the link still works carries a landing; a hold would
    // keep a vehicle up that may be flying its autopilot's own failsafe.
    case Fault::AutopilotLink:
    case Fault::EstimateUnresponsive:  // holding on an estimate that has come loose holds nothing
    case Fault::EstimatorStale: return SafetyMode::Land;
    default: return SafetyMode::Hold;
  }
}
}  // namespace

Supervisor::Supervisor(const Params& p)
    : startup_grace_(p.get_double("startup_grace")),
      imu_timeout_(p.get_double("imu_timeout")),
      odom_timeout_(p.get_double("odometry_timeout")),
      est_timeout_(p.get_double("estimator_timeout")),
      hold_timeout_(p.get_double("hold_timeout")),
      land_timeout_(p.get_double("land_timeout")),
      degenerate_timeout_(p.get_double("degenerate_timeout")),
      response_(p.get_double("command_response_window")),
      response_limit_(p.get_double("command_response_limit")),
      imu_response_(p.get_double("imu_response_limit") > 0 ? p.get_double("imu_response_window") : 0.0,
                    p.get_double("imu_response_limit"),
                    static_cast<int>(std::lround(p.get_double("imu_drift_span") / p.get_double("imu_response_window")))),
      imu_response_limit_(p.get_double("imu_response_limit")),
      imu_drift_limit_(p.get_double("imu_drift_limit")),
      max_tracking_error_(p.get_double("max_tracking_error")),
      terminate_on_land_timeout_(p.get_string("land_timeout_action") == "terminate"),
      land_speed_(p.get_double("land_speed")),
      planner_failures_limit_(static_cast<int>(p.get_int("planner_failures"))),
      max_alt_(p.get_double("max_altitude")),
      min_plan_alt_(p.get_double("min_plan_altitude")),
      fence_margin_(p.get_double("geofence_margin")) {
  const auto& mn = p.get_vector("geofence_min");
  const auto& mx = p.get_vector("geofence_max");
  geofence_.min = Vec3(mn[0], mn[1], mn[2]);
  geofence_.max = Vec3(mx[0], mx[1], mx[2]);
  degenerate_sd_ = p.get_double("degenerate_sd");
}

Box Supervisor::planning_bounds(const Vec3& from) const {
  Box b = geofence_;
  // Inside the fence by the margin (where the fence is that large), so that
  // flying a plan along the fence does not breach it.
  for (int i = 0; i < 3; ++i)
    if (b.max[i] - b.min[i] > 2 * fence_margin_) {
      b.min[i] += fence_margin_;
      b.max[i] -= fence_margin_;
    }
  if (!std::isnan(start_alt_)) b.min.z() = std::max(b.min.z(), std::min(start_alt_ + min_plan_alt_, from.z()));
  return b;
}

void Supervisor::imu(double t, bool valid) {
  if (valid) last_imu_ = t;
}
void Supervisor::odometry(double t, bool valid, bool degenerate, double position_sd) {
  if (!valid) return;
  last_odom_ = t;
  if (!degenerate) {
    degenerate_since_ = last_degenerate_ = -1;
    unlocalized_ = 0.0;
    return;
  }
  if (degenerate_since_ < 0) degenerate_since_ = t;
  // The time since the run's previous sweep counts unless that sweep still
  // localized the vehicle: its scans placed it, along the weak direction
  // too, within degenerate_sd (a tunnel's pilasters and cabinets do).
  if (last_degenerate_ >= 0 && !last_localized_) unlocalized_ += t - last_degenerate_;
  last_degenerate_ = t;
  last_localized_ = degenerate_sd_ > 0 && position_sd <= degenerate_sd_;
}
void Supervisor::estimator(double t, bool valid) {
  if (valid) last_est_ = t;
}

void Supervisor::plan(double t, bool usable) {
  plan_failures_ = usable ? 0 : plan_failures_ + 1;
  if (plan_failures_ >= planner_failures_limit_)
    set_fault(t, Fault::PlannerFailing, true, std::to_string(plan_failures_) + " consecutive plans failed");
  else if (usable)
    set_fault(t, Fault::PlannerFailing, false, "");
}

void Supervisor::raise(double t, Fault f, const std::string& detail) { set_fault(t, f, true, detail); }
void Supervisor::clear(Fault f) { active_.erase(f); }

void Supervisor::set_fault(double t, Fault f, bool on, const std::string& detail) {
  if (on) {
    if (!active_.count(f) && fault_since_ < 0) fault_since_ = t;
    active_[f] = detail;
  } else {
    active_.erase(f);
  }
}

std::string Supervisor::cause_of(Fault f) const {
  const auto it = active_.find(f);
  return it == active_.end() ? to_string(f) : std::string(to_string(f)) + ": " + it->second;
}

void Supervisor::request_land(double t, const std::string& cause) {
  if (mode_ == SafetyMode::Nominal || mode_ == SafetyMode::Hold) set_mode(t, SafetyMode::Land, cause);
}

void Supervisor::set_mode(double t, SafetyMode m, const std::string& cause) {
  if (m == mode_) return;
  if (mode_ == SafetyMode::Land) {  // a later landing measures its own start
    land_start_height_ = std::numeric_limits<double>::quiet_NaN();
    land_timeout_noted_ = false;
  }
  events_.push_back({t, mode_, m, cause});
  mode_ = m;
  mode_since_ = t;
}

std::vector<SafetyEvent> Supervisor::take_new_events() {
  std::vector<SafetyEvent> out(events_.begin() + static_cast<long>(reported_), events_.end());
  reported_ = events_.size();
  return out;
}

void Supervisor::control(double t, const AttitudeCommand& cmd, const VehicleState& estimate, bool airborne) {
  response_.add(t, cmd, estimate, airborne && armed_);
  imu_response_.estimate(t, estimate, airborne && armed_);
  max_command_response_ = std::max(max_command_response_, response_.discrepancy());
  max_imu_response_ = std::max(max_imu_response_, imu_response_.discrepancy() - imu_response_.margin());
  const ImuDrift& drift = imu_response_.drift();
  if (drift.complete()) max_imu_drift_ = std::max(max_imu_drift_, drift.discrepancy() - drift.margin());
  const bool by_commands = response_.window() > 0 && response_.discrepancy() > response_limit_;
  // Until the IMU's biases are learnt, what they may add widens the limit.
  const double imu_limit = imu_response_limit_ + imu_response_.margin();
  const bool by_imu = imu_response_.window() > 0 && imu_response_.discrepancy() > imu_limit;
  const double drift_limit = imu_drift_limit_ + drift.margin();
  const bool by_drift = !by_imu && drift.complete() && drift.discrepancy() > drift_limit;
  // The blind descent brakes from the estimate plus this: the error of the
  // check that tripped, and without a trip the IMU's when it has judged (it
  // needs no drag model), else the commands'. A slow slip's is what it
  // gained over the whole span.
  if (by_drift) velocity_error_ = drift.velocity_error();
  else if (by_imu || (!by_commands && imu_response_.complete())) velocity_error_ = imu_response_.velocity_error();
  else velocity_error_ = response_.velocity_error();
  // One fault with any cause: each means the estimate has come loose, and
  // one check's quiet step must not clear what another saw.
  if (!by_commands && !by_imu && !by_drift)
    return set_fault(t, Fault::EstimateUnresponsive, false, {});  // 50 Hz: no text unless it trips
  std::ostringstream os;
  os.precision(3);
  if (by_drift)
    os << "the estimated velocity drifted " << drift.discrepancy() << " m/s from what the IMU measured over "
       << drift.span() << " s (" << drift.windows() << " windows; limit " << drift_limit << " m/s, of it "
       << drift.margin() << " for the IMU biases' uncertainty)";
  else if (by_imu)
    os << "the estimated velocity changed " << imu_response_.discrepancy() << " m/s less or more than the IMU "
       << "measured over " << imu_response_.window() << " s (limit " << imu_limit << " m/s, of it "
       << imu_response_.margin() << " for the IMU biases' uncertainty)";
  else
    os << "the estimated velocity changed " << response_.discrepancy() << " m/s less or more than the commanded tilt "
       << "asked for over " << response_.window() << " s (limit " << response_limit_ << " m/s)";
  set_fault(t, Fault::EstimateUnresponsive, true, os.str());
}

void Supervisor::tracking(double t, double distance) {
  // A replan starts its path a second ahead of the vehicle, and a brake
  // leaves the path behind: transients of a metre are normal. Off the path
  // for kTrackingPersistence on end is not.
  constexpr double kTrackingPersistence = 3.0;
  if (!(distance > max_tracking_error_)) off_path_since_ = -1;
  else if (off_path_since_ < 0) off_path_since_ = t;
  const bool off = off_path_since_ >= 0 && t - off_path_since_ > kTrackingPersistence;
  if (!off) return set_fault(t, Fault::TrackingError, false, {});  // every control step: no text unless it trips
  std::ostringstream os;
  os.precision(3);
  os << "the estimate has been more than " << max_tracking_error_ << " m from the planned path for "
     << kTrackingPersistence << " s (now " << distance << " m)";
  set_fault(t, Fault::TrackingError, true, os.str());
}

void Supervisor::arm(double t) {
  if (armed_) return;
  armed_ = true;
  armed_at_ = t;
}

SafetyMode Supervisor::update(double t, const Vec3& position, bool landed) {
  // Before the watchdogs arm, sensors and odometry are still starting up on the ground.
  if (!armed_ && t >= startup_grace_) arm(t);
  if (!armed_) return mode_;
  auto age_fault = [&](Fault f, double last, double timeout, const char* what) {
    // A stream that never started counts from arming, so a dead sensor at start-up trips too.
    const double age = t - (last < 0 ? armed_at_ : std::max(last, armed_at_ - timeout));
    std::ostringstream os;
    os << what << " is " << age << " s old (limit " << timeout << " s)";
    set_fault(t, f, age > timeout, os.str());
  };
  age_fault(Fault::ImuStale, last_imu_, imu_timeout_, "IMU");
  age_fault(Fault::OdometryStale, last_odom_, odom_timeout_, "odometry");
  age_fault(Fault::EstimatorStale, last_est_, est_timeout_, "estimator state");
  // Short degenerate spells are normal (an open yard at take-off); a long one
  // means the pose drifts along the direction the scans do not see.
  if (degenerate_timeout_ > 0) {
    const double spell = degenerate_since_ < 0 ? 0.0 : t - degenerate_since_;
    const double unlocalized =
        degenerate_since_ < 0 ? 0.0 : unlocalized_ + (last_localized_ ? 0.0 : t - last_degenerate_);
    std::ostringstream os;
    if (degenerate_sd_ > 0)
      os << "odometry degenerate and unlocalized (position sd above " << degenerate_sd_ << " m) for " << unlocalized
         << " s of a " << spell << " s spell (limit " << degenerate_timeout_ << " s)";
    else
      os << "odometry degenerate for " << spell << " s (limit " << degenerate_timeout_ << " s)";
    set_fault(t, Fault::OdometryDegenerate, unlocalized > degenerate_timeout_, os.str());
  }
  if (position.allFinite()) {
    if (std::isnan(start_alt_)) start_alt_ = position.z();
    Box fence = geofence_;
    if (landing_ || mode_ == SafetyMode::Land) fence.min.z() = -std::numeric_limits<double>::infinity();
    const bool out = !fence.contains(position) || position.z() - start_alt_ > max_alt_;
    std::ostringstream os;
    os << "position (" << position.x() << ", " << position.y() << ", " << position.z() << ") outside the geofence";
    set_fault(t, Fault::Geofence, out, os.str());
  }
  if (active_.empty()) fault_since_ = -1;

  SafetyMode need = SafetyMode::Nominal;
  std::string cause;
  for (const auto& [f, c] : active_) {
    const SafetyMode m = required_mode(f);
    if (static_cast<int>(m) > static_cast<int>(need)) {
      need = m;
      cause = std::string(to_string(f)) + ": " + c;
    } else if (cause.empty()) {
      cause = std::string(to_string(f)) + ": " + c;
    }
  }
  switch (mode_) {
    case SafetyMode::Nominal:
      if (need != SafetyMode::Nominal) set_mode(t, need, cause);
      break;
    case SafetyMode::Hold:
      if (need == SafetyMode::Nominal) set_mode(t, SafetyMode::Nominal, "faults cleared");
      else if (need == SafetyMode::Land) set_mode(t, SafetyMode::Land, cause);
      else if (t - mode_since_ > hold_timeout_)
        set_mode(t, SafetyMode::Land, cause + " (persisted " + std::to_string(hold_timeout_) + " s in hold)");
      break;
    case SafetyMode::Land:
      if (std::isnan(land_start_height_)) land_start_height_ = position.z() - (std::isnan(start_alt_) ? 0.0 : start_alt_);
      if (landed) {
        set_mode(t, SafetyMode::Disarm, "landed");
      } else if (t - mode_since_ > land_timeout_) {
        // A landing that started high is no reason to cut the motors in the air (from 30 m at
        // 0.5 m/s it takes 60 s). The descent is commanded open loop at land_speed, so once it has
        // covered the height it started from (and a metre) the vehicle is down whatever the
        // estimate says (a stale one stays up); until then it descends on.
        const double covered = land_speed_ * (t - mode_since_);
        char h[96];
        std::snprintf(h, sizeof h, "%.1f m up at the start, %.1f m now", land_start_height_, position.z());
        if (terminate_on_land_timeout_) {
          set_mode(t, SafetyMode::Disarm, "landing took longer than land_timeout (land_timeout_action: terminate)");
        } else if (covered >= land_start_height_ + 1.0) {
          set_mode(t, SafetyMode::Disarm,
                   std::string("landing took longer than land_timeout and its descent at land_speed has covered the "
                               "height it started from (") + h + ")");
        } else if (!land_timeout_noted_) {
          land_timeout_noted_ = true;
          events_.push_back({t, mode_, mode_, std::string("landing took longer than land_timeout (") + h +
                                                   "): descending on until the touchdown"});
        }
      }
      break;
    case SafetyMode::Disarm:
      break;
  }
  return mode_;
}

}  // namespace kestrel
