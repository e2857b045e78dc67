#include "compare_runner.hpp"

#include <time.h>

#include <chrono>
#include <cmath>

namespace kestrel::cli {
namespace {
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

TaskResult run_task(Planner& planner, const ObstacleMapPtr& map, const Box& bounds, const Vec3& start,
                    const Vec3& goal, const ProtocolSettings& s) {
  TaskResult r;
  Trajectory flown;
  KinematicState state;
  state.p = start;
  double t = 0;
  for (int i = 0; i < s.max_replans; ++i) {
    PlanRequest rq;
    rq.start_time = t;
    rq.start = state;
    rq.goal = goal;
    rq.map = map;
    rq.bounds = bounds;
    rq.time_budget = s.budget;
    rq.deterministic = s.fixed_charge;
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = process_cpu_s();
    PlanResult res;
    try {
      res = planner.plan(rq);
    } catch (const std::exception& e) {
      res.status = PlanStatus::Error;
      res.reason = e.what();
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    r.plan_cpu_times_s.push_back(process_cpu_s() - c0);
    ++r.plans;
    r.last_status = res.status;
    r.plan_times_s.push_back(dt);
    r.max_plan_time_s = std::max(r.max_plan_time_s, dt);
    r.expansions += res.stats.expansions;
    const bool ok = usable(res.status) && !res.trajectory.empty();
    if (ok) {
      flown = flown.empty() ? res.trajectory : flown.spliced(res.trajectory);
    } else if (flown.empty() || t >= flown.end_time() - 1e-9) {
      // Nothing left to fly on: the task fails (as in the paper's protocol).
      r.failure = std::string(to_string(res.status)) + (res.reason.empty() ? "" : ": " + res.reason);
      break;
    }
    const KinematicState end = flown.sample(flown.end_time());
    if ((end.p - goal).norm() < s.goal_tolerance && end.v.norm() < 0.05 && t + s.replan_ahead >= flown.end_time()) {
      r.success = true;
      break;
    }
    t = std::min(t + s.replan_ahead, flown.end_time());
    state = flown.sample(t);
    state.a.setZero();
  }
  if (!r.success && r.failure.empty()) r.failure = "goal not reached within max_replans";
  r.duration_s = flown.duration();
  r.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const auto& seg : flown.segments()) {
    r.control_cost += seg.u.squaredNorm() * seg.duration;
    // Path length: the chord sum at 5 cm-ish steps, both segment ends included.
    const int steps = std::max(1, static_cast<int>(std::ceil(seg.duration / 0.05)));
    for (int i = 1; i <= steps; ++i)
      r.path_length_m += (seg.at(seg.duration * i / steps).p - seg.at(seg.duration * (i - 1) / steps).p).norm();
    for (double u = 0; u <= seg.duration; u += 0.05) {
      const KinematicState k = seg.at(u);
      r.min_clearance_m = std::min(r.min_clearance_m, map->distance(k.p));
      r.max_speed = std::max(r.max_speed, k.v.norm());
    }
  }
  return r;
}

}  // namespace kestrel::cli
