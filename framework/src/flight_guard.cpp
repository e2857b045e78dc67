// The flight loop's trajectory guard (see trajectory_guard.hpp): each new map,
// and each plan as it arrives, is checked against the trajectory ahead. An
// obstacle far enough ahead gets an immediate replan (the next 1 Hz tick may be
// too late); one closer than the committed part plus a stopping distance makes
// the vehicle brake to a stop at once and replan from rest, unless a plan
// already under way knows the obstacle and comes in time.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "flight_loop.hpp"
#include "flight_records.hpp"
#include "kestrel/trajectory_guard.hpp"

namespace kestrel {

void FlightLoop::guard_trajectory(double t) {
  const double clearance = cfg_.supervisor.get_double("guard_clearance");
  if (clearance <= 0.0 || !following_ || trajectory_.empty() || !nominal(modes_.mode()) || !map_) return;
  if (braking_) return;  // stopping already; the plan from rest is on its way
  // The vehicle flies somewhere between now and its waypoint (which leads it by
  // the tracker's t0, or lags when the tracker holds it).
  const double from = std::min(t, track_.trajectory_time);
  const double to = std::max(t, track_.trajectory_time) + cfg_.supervisor.get_double("guard_horizon");
  const std::optional<GuardHit> hit = first_blocked(trajectory_, from, to, *map_, clearance);
  if (!hit) return;

  const double a_brake = brake_acceleration_;
  // A plan under way that was made on a map already showing this obstacle
  // avoids it. If it splices in early enough for the vehicle to stop after
  // the splice, wait for it: braking now would throw it away, and with it
  // the committed part of the trajectory, for a plan from rest a second later.
  if (pending_plan_ && pending_plan_->generation == plan_generation_ && pending_plan_->request.map) {
    const PlanRequest& rq = pending_plan_->request;
    const std::optional<GuardHit> known = first_blocked(trajectory_, from, to, *rq.map, clearance);
    const double t_in = std::max(rq.start_time, pending_plan_->due);  // it changes nothing before either
    if (known && known->t <= hit->t + 1e-6 && hit->t > t_in + rq.start.v.norm() / a_brake + dt_) return;
  }
  // A replan keeps the trajectory up to t_plan ahead of the waypoint: if the
  // vehicle can still stop after that, a new plan in time is enough.
  const double t_splice = track_.trajectory_time + std::max(cfg_.slots.at("planning").latency, dt_);
  const double v_splice = trajectory_.sample(t_splice).v.norm();
  const bool replan_in_time = hit->t > t_splice + v_splice / a_brake + dt_;
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << "trajectory runs into an obstacle of the newest map at (" << hit->p.x()
     << ", " << hit->p.y() << ", " << hit->p.z() << "), " << hit->distance << " m from it, in " << hit->t - t << " s: "
     << (replan_in_time ? "replanning now" : "braking to a stop and replanning");
  if (replan_in_time) {
    if (guard_replanning_) return;  // asked already; the plan is on its way
    ++guard_replans_;
  } else {
    ++guard_stops_;
    braking_ = true;
    trajectory_ = braking_trajectory(t, state_.position, state_.velocity, a_brake);
    guarded(t, "tracking", [&] { p_.tracker->set_trajectory(trajectory_, plan_yaw_); });
    path_ = trajectory_.sample_positions(0.05);
    observe([&](FlightObserver& o) { o.on_plan(t, path_); });  // operator console
  }
  // A plan under way was made on the old map: drop it, plan again now.
  pending_plan_.reset();
  ++plan_generation_;
  replan_now_ = true;
  guard_replanning_ = true;
  std::cerr << "\n[guard] t=" << std::fixed << std::setprecision(2) << t << " " << os.str() << "\n";
  record_log(rec_, t, "warn", "guard", os.str());
  observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "guard", os.str()); });
}

}  // namespace kestrel
