// The tracking slot's cases (kestrel/slots/tracking.hpp): waypoints on the
// trajectory, the end reached, a replan spliced without going back, NaN
// states survived, clear() obeyed.
#include <cmath>
#include <limits>
#include <sstream>

#include "cases.hpp"
#include "kestrel/slots/tracking.hpp"

namespace kestrel::testing {

namespace {

// 6 m along x at 1 m/s: accelerate, cruise, brake.
Trajectory line(double t0) {
  Trajectory t(t0);
  t.append({1.0, Vec3(0, 0, 1), Vec3::Zero(), Vec3(1, 0, 0)});
  t.append({5.0, Vec3(0.5, 0, 1), Vec3(1, 0, 0), Vec3::Zero()});
  t.append({1.0, Vec3(5.5, 0, 1), Vec3(1, 0, 0), Vec3(-1, 0, 0)});
  return t;
}

void require_on(const Trajectory& traj, const TrackingOutput& o, const std::string& when) {
  require(o.waypoint.position.allFinite() && std::isfinite(o.waypoint.yaw), when + ": a non-finite waypoint");
  require(o.trajectory_time >= traj.start_time() - 1e-9 && o.trajectory_time <= traj.end_time() + 1e-9,
          when + ": trajectory_time " + std::to_string(o.trajectory_time) + " is outside the trajectory");
  const Vec3 want = traj.sample(o.trajectory_time).p;
  require((o.waypoint.position - want).norm() <= 1e-6, when + ": the waypoint " + str(o.waypoint.position) +
                                                           " is not the trajectory's point " + str(want));
}

// The vehicle flies onto each waypoint; returns the step count to Finished (-1: never).
int follow(Tracker& tr, const Trajectory& traj, double t0, double t_end, double* t_out) {
  Vec3 p = traj.sample(traj.start_time()).p;
  int k = 0;
  for (double t = t0; t <= t_end; t += 0.02, ++k) {
    const TrackingOutput o = tr.step(resting_state(p, t), t);
    require_on(traj, o, "t = " + std::to_string(t));
    if (o.status == TrackingStatus::Finished) {
      *t_out = t;
      return k;
    }
    p = o.waypoint.position;
  }
  return -1;
}

std::string idle_without(ConformanceSubject& s) {
  auto tr = s.make<Tracker>();
  const TrackingOutput o = tr->step(resting_state(Vec3(0, 0, 1), 0.0), 0.0);
  require(o.status == TrackingStatus::Idle, std::string("no trajectory, yet ") + to_string(o.status));
  tr->set_trajectory(line(0.0), 0.0);
  tr->step(resting_state(Vec3(0, 0, 1), 0.02), 0.02);
  tr->clear();
  const TrackingOutput c = tr->step(resting_state(Vec3(0, 0, 1), 0.04), 0.04);
  require(c.status == TrackingStatus::Idle, std::string("after clear(), ") + to_string(c.status));
  return "";
}

std::string on_trajectory_to_end(ConformanceSubject& s) {
  auto tr = s.make<Tracker>();
  const Trajectory traj = line(10.0);
  tr->set_trajectory(traj, 0.0);
  double t_fin = 0;
  const int steps = follow(*tr, traj, 10.0, 10.0 + traj.duration() + 20.0, &t_fin);
  require(steps >= 0, "a perfectly followed 7 s trajectory is not Finished after 27 s");
  const TrackingOutput o = tr->step(resting_state(traj.sample(traj.end_time()).p, t_fin + 0.02), t_fin + 0.02);
  require((o.waypoint.position - traj.sample(traj.end_time()).p).norm() <= 1e-6,
          "Finished, but the waypoint is not the trajectory's end");
  return "Finished " + std::to_string(t_fin - traj.end_time()) + " s after the trajectory's end";
}

// A replan splices onto the kept prefix: the waypoint time goes on from where it was.
std::string replan_continues(ConformanceSubject& s) {
  auto tr = s.make<Tracker>();
  const Trajectory first = line(0.0);
  tr->set_trajectory(first, 0.0);
  Vec3 p = first.sample(0.0).p;
  TrackingOutput o;
  for (double t = 0; t <= 3.0; t += 0.02) {
    o = tr->step(resting_state(p, t), t);
    p = o.waypoint.position;
  }
  const double before = o.trajectory_time;
  require(before > 0.5, "after 3 s of perfect following the waypoint time is still " + std::to_string(before));
  Trajectory tail(before);
  const KinematicState k = first.sample(before);
  tail.append({2.0, k.p, k.v, Vec3(0, 0.2, 0)});
  tail.append({2.0, k.p + 2.0 * k.v + Vec3(0, 0.4, 0), k.v + Vec3(0, 0.4, 0), -k.v / 2.0 - Vec3(0, 0.2, 0)});
  const Trajectory spliced = first.spliced(tail);
  tr->set_trajectory(spliced, 0.0);
  const TrackingOutput n = tr->step(resting_state(p, 3.02), 3.02);
  require_on(spliced, n, "after the replan");
  require(n.trajectory_time >= before - 1e-9, "after a replan that contains it the waypoint time went back from " +
                                                  std::to_string(before) + " to " + std::to_string(n.trajectory_time));
  return "";
}

std::string nan_state(ConformanceSubject& s) {
  auto tr = s.make<Tracker>();
  const Trajectory traj = line(0.0);
  tr->set_trajectory(traj, 0.0);
  tr->step(resting_state(Vec3(0, 0, 1), 0.0), 0.0);
  VehicleState bad = resting_state(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 1), 0.02);
  const TrackingOutput o = tr->step(bad, 0.02);
  require_on(traj, o, "a NaN state");
  return to_string(o.status);
}

}  // namespace

void add_tracking_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"tracking.idle.without_trajectory", "no trajectory, or after clear(): Idle", true, idle_without});
  out.push_back({"tracking.waypoint.on_trajectory",
                 "every waypoint is the trajectory's point at trajectory_time; followed, it ends Finished at the end",
                 true, on_trajectory_to_end});
  out.push_back({"tracking.replan.continues",
                 "a new trajectory that contains the waypoint time: the waypoint time goes on, never back", true,
                 replan_continues});
  out.push_back({"tracking.nan_state.handled", "a NaN vehicle state: no exception, a finite waypoint on the trajectory",
                 true, nan_state});
}

}  // namespace kestrel::testing
