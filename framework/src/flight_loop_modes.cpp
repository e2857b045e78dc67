// The flight loop's mission step: the supervisor's changes and the mission's
// intents fired as flight-mode events (flight_mode.hpp), and what each mode
// flies (the failsafe's hold or landing, the mission's waypoints and plans).
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "flight_loop.hpp"
#include "flight_records.hpp"
#include "kestrel/stop_signal.hpp"

namespace kestrel {
namespace {

// The flight event a change of the supervisor's mode is.
FlightEvent event_of(SafetyMode to) {
  switch (to) {
    case SafetyMode::Nominal: return FlightEvent::Resume;
    case SafetyMode::Hold: return FlightEvent::Hold;
    case SafetyMode::Land: return FlightEvent::FailsafeLand;
    case SafetyMode::Disarm: break;
  }
  return FlightEvent::Disarm;
}

}  // namespace

void FlightLoop::fire(double t, FlightEvent e, const std::string& cause) {
  const FlightModeChange* c = modes_.apply(t, e, cause);
  if (!c) return;  // not a change in this mode (the table has no row): nothing to say
  std::ostringstream msg;
  msg << std::fixed << std::setprecision(2) << "t=" << t << " flight mode " << to_string(c->from) << " -> "
      << to_string(c->to) << " on " << to_string(e) << ": " << cause;
  if (rec_) {
    rec_->write_record(kModeRecord, t, {}, {to_string(c->from), to_string(e), to_string(c->to), cause});
    record_log(rec_, t, "info", "executive", msg.str());
  }
  observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Info, "executive", msg.str()); });  // operator console
}

void FlightLoop::follow_supervisor(double t) {
  for (const SafetyEvent& ev : sup_.take_new_events()) {
    std::cerr << "\n[failsafe] t=" << std::fixed << std::setprecision(2) << ev.t << " " << to_string(ev.from) << " -> "
              << to_string(ev.to) << ": " << ev.cause << "\n";
    if (rec_) rec_->write_record(kFailsafeRecord, ev.t, {}, {to_string(ev.from), to_string(ev.to), ev.cause});
    observe([&](FlightObserver& o) {  // operator console
      o.on_event(ev.t, LogLevel::Warn, "failsafe", std::string(to_string(ev.from)) + " -> " + to_string(ev.to) + ": " + ev.cause);
    });
    // The loop takes the supervisor's changes here, once a mission step (a
    // land requested in between is flown from this step on).
    if (ev.to != ev.from) fire(t, event_of(ev.to), ev.cause);  // from == to: a note (the overlong landing)
  }
}

bool FlightLoop::start_blind_descent(double t) {
  const bool unresponsive = sup_.active(Fault::EstimateUnresponsive);
  if (!unresponsive && !sup_.active(Fault::EstimatorStale)) return false;
  const bool was_nominal = nominal(modes_.mode());
  fire(t, FlightEvent::EstimateLost, unresponsive ? "estimate_unresponsive" : "estimator_stale");
  if (modes_.mode() != FlightMode::BlindDescent) return false;  // refused (not in the air)
  if (was_nominal) enter_failsafe(t);  // before the supervisor's own step sees the fault (10 Hz)
  // The supervisor lands with it, whatever the fault does next: the check
  // that raised it watches the commands, which change once braking starts,
  // and a fault gone before the supervisor's step left the supervisor
  // nominal, so the touchdown never disarmed and the flight sat on the
  // ground armed until max_time, its cause unrecorded (a tunnel run).
  sup_.request_land(t, sup_.cause_of(unresponsive ? Fault::EstimateUnresponsive : Fault::EstimatorStale));
  const Eigen::Vector2d v = state_.velocity.head<2>() + sup_.velocity_error();
  blind_.emplace(v.allFinite() ? v : Eigen::Vector2d::Zero(), std::isfinite(state_.yaw()) ? state_.yaw() : 0.0);
  record_log(rec_, t, "warn", "supervisor",
             "blind descent: braking from an estimated true velocity of (" + std::to_string(v.x()) + ", " +
                 std::to_string(v.y()) + ") m/s");
  return true;
}

void FlightLoop::step_mission(double t) {
  if (watchdog_ && watchdog_->tripped() && !sup_.active(Fault::LoopStalled)) {
    // The loop is back after the watchdog handed the vehicle over: follow it down.
    std::lock_guard<std::mutex> l(stall_mutex_);
    sup_.raise(t, Fault::LoopStalled, stall_message_);
    record_log(rec_, t, "error", "watchdog", stall_message_);
  }
  // On the ground, by the estimate (never the truth): land_detector.hpp.
  // The map's ground counts only while the descent is flown on a live
  // estimate (not on the way to a clear spot at altitude, not in a blind
  // descent's frozen state) and only near the start height: a floor the
  // height drift has moved, not a roof the vehicle hovers over.
  double ground = std::numeric_limits<double>::quiet_NaN();
  const bool descending = landing() && !approach_.relocating() && modes_.mode() != FlightMode::BlindDescent;
  if (descending && map_ && state_.valid) {
    constexpr double kGroundDepth = 3.0;  // m below the vehicle looked at: a landing's last metres
    constexpr double kFloorDrift = 1.0;   // m from the start height a mapped floor may lie
    const std::optional<double> g = landing_ground_.update(
        mapped_ground_near(*map_, state_.position, kGroundDepth, kGroundRadius), state_.position.head<2>());
    if (g && std::abs(*g - initial_.position.z()) <= kFloorDrift) ground = *g;
  } else {
    landing_ground_.reset();
  }
  land_detector_.update(t, landing(), state_.position.z(), initial_.position.z(), state_.velocity.z(), ground);
  if (const int sig = pending_stop_signal(); sig != 0 && !stop_requested_) {
    // SIGINT / SIGTERM (stop_signal.hpp): land here, then the run ends as a landed flight does.
    stop_requested_ = true;
    const std::string why = std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " received: landing, then exiting";
    sup_.request_land(t, why);
    mission_.land_now();
    record_log(rec_, t, "warn", "executive", why);
    observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "executive", why); });
  }
  if (stop_requested_ && stop_signal_count() > stop_signals_seen_) {
    // Another signal while landing: the safe answer is the landing already under way.
    if (stop_signals_seen_ > 0) {
      const std::string why = "stop signal " + std::to_string(stop_signal_count()) +
                              " ignored: the landing goes on (SIGKILL would leave the vehicle to its autopilot's failsafe)";
      std::cerr << "\nkestrel: " << why << "\n";
      record_log(rec_, t, "warn", "executive", why);
      observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "executive", why); });
    }
    stop_signals_seen_ = stop_signal_count();
  }
  if (modes_.mode() == FlightMode::Pilot) return;  // the pilot flies: no mission, no failsafe of ours
  // A plugin that threw is a fault until it has stepped cleanly for a while.
  constexpr double kThrowMemory = 1.0;
  std::string thrown;
  for (const auto& [slot, tm] : last_throw_)
    if (t - tm.first < kThrowMemory) thrown = tm.second;
  if (!thrown.empty()) sup_.raise(t, Fault::PluginThrew, thrown);
  else sup_.clear(Fault::PluginThrew);
  const bool was_nominal = nominal(modes_.mode());
  sup_.landing(landing());
  sup_.update(t, state_.position, land_detector_.landed());
  follow_supervisor(t);
  if (!nominal(modes_.mode())) return step_failsafe(t, was_nominal);
  // Back from a hold, a goto plans afresh (stop_following dropped its plan);
  // a mission that was over before the hold is over again.
  const MissionIntent::Kind k = intent_.kind;
  if (modes_.mode() == FlightMode::Mission && (k == MissionIntent::Done || k == MissionIntent::Failed))
    fire(t, FlightEvent::MissionEnd, "the mission was over before the hold");
  if (modes_.mode() == FlightMode::MissionOver) return;
  if (modes_.mode() == FlightMode::Standby) {
    if (!sup_.armed()) return;  // on the ground, waiting for a valid state
    if (fc_.reported && !fc_.in_control) return;  // the flight controller hands over first (armed, guided)
    fire(t, FlightEvent::Arm, "the supervisor armed: " + mission_.phase());
  }
  step_intent(t);
}

void FlightLoop::step_failsafe(double t, bool was_nominal) {
  apply_operator(t);  // operator console: in a failsafe only "land" changes anything
  if (was_nominal) enter_failsafe(t);
  waypoint_ = {t, hold_p_, hold_yaw_};
  if (failsafe_landing(modes_.mode())) waypoint_.position = landing_waypoint(t);
  else approach_.forget();
}

void FlightLoop::enter_failsafe(double t) {
  hold_p_ = state_.position;
  hold_yaw_ = state_.yaw();
  stop_following(t);
}

void FlightLoop::judge_goals() {
  const Json& results = mission_.results();
  const GroundTruthSource* gt = p_.hardware->ground_truth();
  for (; results_judged_ < results.size(); ++results_judged_) {
    const Json& r = results[results_judged_];
    if (!gt || !r.contains("goal")) continue;
    const Vec3 goal(r["goal"][0].get<double>(), r["goal"][1].get<double>(), r["goal"][2].get<double>());
    const double e = (gt->truth().pose.position - goal).norm();
    goal_error_ = std::isnan(goal_error_) ? e : std::max(goal_error_, e);
    const double flown = metrics_.distance_flown();
    const double limit = std::max(cfg_.mission.goal_miss_floor, cfg_.mission.goal_miss_fraction * flown);
    if (cfg_.mission.goal_miss_fraction > 0 && e > limit && goal_missed_.empty()) {
      std::ostringstream os;
      os.precision(3);
      os << "goal missed by the truth: " << r["type"].get<std::string>() << " " << results_judged_ + 1
         << " was reached by the estimate " << e << " m from its goal (limit " << limit << " m, "
         << cfg_.mission.goal_miss_fraction * 100 << " % of the " << flown << " m flown, at least "
         << cfg_.mission.goal_miss_floor << " m)";
      goal_missed_ = os.str();
    }
  }
}

void FlightLoop::step_intent(double t) {
  apply_operator(t);  // operator console: goals, hold, land
  const MissionIntent::Kind was = intent_.kind;
  intent_ = mission_.update(t, state_, track_, land_detector_.landed());
  judge_goals();
  // The table refuses what is no change (a land task already being flown).
  if (intent_.kind == MissionIntent::Land) fire(t, FlightEvent::LandTask, mission_.phase());
  else if (intent_.kind == MissionIntent::HoldAt || intent_.kind == MissionIntent::FollowPlan)
    fire(t, FlightEvent::MissionTask, mission_.phase());
  // Landing starts where the vehicle was last sent (the last goto's goal), not
  // at a hold point left over from an earlier task.
  if (intent_.kind == MissionIntent::Land && was != MissionIntent::Land) {
    hold_p_ = waypoint_.position;
    hold_yaw_ = waypoint_.yaw;
  }
  if (intent_.kind != MissionIntent::Land) approach_.forget();
  // Only a goto follows a plan (and has its tracking error measured).
  if (intent_.kind != MissionIntent::FollowPlan && following_) stop_following(t);
  switch (intent_.kind) {
    case MissionIntent::HoldAt:
      waypoint_ = intent_.waypoint;
      hold_p_ = waypoint_.position;
      hold_yaw_ = waypoint_.yaw;
      break;
    case MissionIntent::FollowPlan: {
      const bool fresh = intent_.new_goal || !following_ || (goal_ - intent_.goal).norm() > 1e-6;
      goal_ = intent_.goal;
      plan_yaw_ = intent_.yaw;
      if (fresh) {
        stop_following(t);  // whatever was flown before: a new goal plans afresh
        following_ = true;
        pending_plan_.reset();
        track_ = TrackingOutput();
        maybe_plan(t, true);
      }
      if (!trajectory_.empty()) {
        guarded(t, "tracking", [&] { track_ = p_.tracker->step(state_, t); });
        // Case 2: a plan spliced onto the trajectory the vehicle has left is
        // no use; drop one under way and plan from where the vehicle is (the
        // tracker asks every step until the new plan arrives: ask once).
        const bool asked = (pending_plan_ || async_running_) && last_request_from_current_;
        if (track_.status == TrackingStatus::ReplanRequested && !asked) {
          pending_plan_.reset();
          ++plan_generation_;
          replan_now_ = replan_from_current_ = true;
        }
        if (track_.status != TrackingStatus::Idle) waypoint_ = track_.waypoint;
      } else {
        waypoint_ = {t, hold_p_, plan_yaw_};
      }
      break;
    }
    case MissionIntent::Land:
      waypoint_ = {t, landing_waypoint(t), hold_yaw_};
      break;
    case MissionIntent::Done:
    case MissionIntent::Failed: {
      // Only once: from MissionOver the mission is not stepped.
      const bool failed = intent_.kind == MissionIntent::Failed;
      fire(t, FlightEvent::MissionEnd, failed ? "mission failed: " + mission_.failure() : "mission done");
      done_t_ = t;
      if (failed) sup_.request_land(t, "mission failed: " + mission_.failure());
      break;
    }
  }
  if (rec_) {
    const Vec3& p = waypoint_.position;
    rec_->write_record(kWaypointRecord, t, {p.x(), p.y(), p.z(), waypoint_.yaw}, {to_string(track_.status), mission_.phase()});
  }
}

void FlightLoop::stop_following(double t) {
  following_ = false;
  trajectory_ = Trajectory();
  replan_now_ = replan_from_current_ = guard_replanning_ = braking_ = false;
  path_.clear();
  guarded(t, "tracking", [&] { p_.tracker->clear(); });
}

Vec3 FlightLoop::landing_waypoint(double t) {
  const Vec3 from(hold_p_.x(), hold_p_.y(), std::max(state_.position.z(), hold_p_.z()));
  std::string note;
  const Vec3 wp = approach_.waypoint(*map_, from, state_.position, initial_.position.z(), &note, t);
  if (!note.empty()) {
    record_log(rec_, t, "warn", "supervisor", note);
    observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "supervisor", note); });
  }
  return wp;
}

}  // namespace kestrel
