// The planning slot's cases (kestrel/slots/planning.hpp): bad requests give
// their PlanStatus and never an exception, the time budget holds, the
// fixed-charge mode repeats itself, a usable trajectory is one to fly.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <sstream>

#include "cases.hpp"
#include "kestrel/slots/planning.hpp"
#include "scenes.hpp"

namespace kestrel::testing {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The doorway problem: through a 3 m door in a wall (the straight line hits
// the wall), inside a finite geofence.
PlanRequest doorway_request() {
  PlanRequest r;
  r.start_time = 1.0;
  r.start.p = Vec3(-6, -4, 1.5);
  r.start.v = Vec3(0.2, 0.1, 0.0);
  r.goal = Vec3(6, -4, 1.5);
  r.map = scenes::wall_with_door();
  r.bounds = Box{Vec3(-9, -9, 0.5), Vec3(9, 9, 5.0)};
  r.time_budget = 2.0;
  r.deterministic = true;  // reproducible: the same problem gives the same answer on every machine
  return r;
}

// The clearance the plugin promises: its `d_min` parameter, the slot's
// convention for it (planning.hpp). Without one, at least a voxel's
// half-diagonal from every obstacle centre: clear of every occupied voxel
// (a point inside one is closer to its centre than that).
double d_min_of(ConformanceSubject& s, const Params& p, const ObstacleMap& map) {
  const ParamSpec* spec = s.schema().find("d_min");
  const double half_voxel = 0.5 * std::sqrt(3.0) * map.resolution();
  return spec && (spec->type == ParamType::Double || spec->type == ParamType::Int)
             ? std::max(p.get_double("d_min"), half_voxel)
             : half_voxel;
}

// Plans, turning an exception into the failure the contract forbids.
PlanResult plan_no_throw(Planner& planner, const PlanRequest& r, const std::string& what) {
  try {
    return planner.plan(r);
  } catch (const std::exception& e) {
    fail("plan() threw for " + what + ": " + e.what());
  }
}

std::string outcome(const PlanResult& r) { return std::string(to_string(r.status)) + (r.reason.empty() ? "" : " (" + r.reason + ")"); }

PlanResult usable_doorway_plan(ConformanceSubject& s, double* d_min, PlanRequest* req) {
  const Params p = s.params();
  auto planner = s.make<Planner>(p);
  *req = doorway_request();
  *d_min = d_min_of(s, p, *req->map);
  const PlanResult r = plan_no_throw(*planner, *req, "the doorway problem");
  require(usable(r.status), "the doorway problem (an open door 3 m wide) was not solved: " + outcome(r));
  require(!r.trajectory.empty(), "a usable status with an empty trajectory");
  return r;
}

std::string start_in_obstacle(ConformanceSubject& s) {
  auto planner = s.make<Planner>();
  PlanRequest r = doorway_request();
  r.start.p = Vec3(-0.125, -5.125, 1.625);  // a voxel centre of the wall
  r.start.v.setZero();
  const PlanResult res = plan_no_throw(*planner, r, "a start inside an obstacle");
  if (!usable(res.status)) return outcome(res);
  // A usable answer must leave the obstacle, never go deeper into it.
  double prev = r.map->distance(r.start.p);
  for (double t = res.trajectory.start_time(); t <= res.trajectory.end_time(); t += 0.01) {
    const double d = r.map->distance(res.trajectory.sample(t).p);
    require(d >= prev - 0.01 || d > 0.5, "from a start inside an obstacle the trajectory goes deeper in at t = " +
                                             std::to_string(t));
    if (d > 0.5) break;
    prev = d;
  }
  return outcome(res);
}

std::string expect_status(ConformanceSubject& s, const PlanRequest& r, PlanStatus want, const std::string& what) {
  auto planner = s.make<Planner>();
  const PlanResult res = plan_no_throw(*planner, r, what);
  require(res.status == want, what + ": got " + outcome(res) + ", the contract says " + to_string(want));
  require(res.trajectory.empty(), what + ": a non-usable status with a trajectory");
  return outcome(res);
}

std::string goal_in_obstacle(ConformanceSubject& s) {
  PlanRequest r = doorway_request();
  r.goal = Vec3(-0.125, 5.125, 1.625);  // a voxel centre of the wall
  return expect_status(s, r, PlanStatus::InvalidGoal, "a goal inside an obstacle");
}

std::string goal_outside_bounds(ConformanceSubject& s) {
  PlanRequest r = doorway_request();
  r.goal = Vec3(6, -4, 7.0);  // above the geofence's top at 5 m
  return expect_status(s, r, PlanStatus::InvalidGoal, "a goal outside the bounds");
}

std::string nan_request(ConformanceSubject& s) {
  PlanRequest a = doorway_request();
  a.start.p.x() = kNaN;
  expect_status(s, a, PlanStatus::InvalidStart, "NaN in the start position");
  PlanRequest b = doorway_request();
  b.start.v.y() = kNaN;
  expect_status(s, b, PlanStatus::InvalidStart, "NaN in the start velocity");
  PlanRequest c = doorway_request();
  c.goal.z() = kNaN;
  expect_status(s, c, PlanStatus::InvalidGoal, "NaN in the goal");
  return "";
}

std::string empty_map(ConformanceSubject& s) {
  auto planner = s.make<Planner>();
  PlanRequest r = doorway_request();
  r.map = make_empty_obstacle_map();
  const PlanResult res = plan_no_throw(*planner, r, "an empty map");
  require(usable(res.status), "nothing in the way, yet " + outcome(res));
  require(!res.trajectory.empty(), "a usable status with an empty trajectory");
  return outcome(res);
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Measured in CPU time of this process: on a loaded machine a planner that
// stops by the wall clock gets less CPU than wall time, never more, so the
// bound holds however busy the machine is, and still catches a planner that
// ignores its budget (it spends CPU past it). The wall time is reported.
std::string time_budget(ConformanceSubject& s) {
  auto planner = s.make<Planner>();
  PlanRequest warm = doorway_request();  // lazily built tables are not the budget's business
  warm.map = make_empty_obstacle_map();
  warm.deterministic = false;
  warm.time_budget = 0.2;
  plan_no_throw(*planner, warm, "an empty map");
  PlanRequest r = doorway_request();
  r.map = scenes::sealed_box(r.goal);  // unreachable: a planner may spend its whole budget
  r.deterministic = false;
  r.time_budget = 0.5;
  const double c0 = process_cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  const PlanResult res = plan_no_throw(*planner, r, "an unreachable goal");
  const double cpu = process_cpu_seconds() - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::ostringstream m;
  m << "budget " << r.time_budget << " s: " << cpu << " s CPU, " << wall << " s wall, " << outcome(res);
  require(cpu <= 1.5 * r.time_budget, m.str() + ": over 1.5x the budget");
  require(res.status != PlanStatus::ExactSolution, m.str() + ": an exact solution to an unreachable goal");
  return m.str();
}

bool same(const Trajectory& a, const Trajectory& b) {
  if (a.start_time() != b.start_time() || a.segments().size() != b.segments().size()) return false;
  for (size_t i = 0; i < a.segments().size(); ++i) {
    const auto &x = a.segments()[i], &y = b.segments()[i];
    if (x.duration != y.duration || x.p0 != y.p0 || x.v0 != y.v0 || x.u != y.u) return false;
  }
  return true;
}

std::string fixed_charge_deterministic(ConformanceSubject& s) {
  const PlanRequest r = doorway_request();
  auto one = s.make<Planner>();
  const PlanResult a = plan_no_throw(*one, r, "the doorway problem");
  const PlanResult b = plan_no_throw(*one, r, "the doorway problem, again");
  const PlanResult c = plan_no_throw(*s.make<Planner>(), r, "the doorway problem on a fresh instance");
  require(a.status == b.status && same(a.trajectory, b.trajectory),
          "the same request twice on one instance gave different results (" + outcome(a) + " / " + outcome(b) + ")");
  require(a.status == c.status && same(a.trajectory, c.trajectory),
          "the same request on a fresh instance gave a different result (" + outcome(a) + " / " + outcome(c) + ")");
  return outcome(a) + ", " + std::to_string(a.trajectory.segments().size()) + " segments, bit for bit";
}

std::string starts_at_request(ConformanceSubject& s) {
  double d_min = 0;
  PlanRequest r;
  const PlanResult res = usable_doorway_plan(s, &d_min, &r);
  require(res.trajectory.start_time() == r.start_time, "starts at t = " + std::to_string(res.trajectory.start_time()) +
                                                          ", the request's start_time is " + std::to_string(r.start_time));
  const KinematicState k = res.trajectory.sample(r.start_time);
  require((k.p - r.start.p).norm() <= 1e-6, "starts at " + str(k.p) + ", the request at " + str(r.start.p));
  require((k.v - r.start.v).norm() <= 1e-6, "starts at velocity " + str(k.v) + ", the request's is " + str(r.start.v));
  return "";
}

std::string continuous(ConformanceSubject& s) {
  double d_min = 0;
  PlanRequest r;
  const PlanResult res = usable_doorway_plan(s, &d_min, &r);
  const auto& segs = res.trajectory.segments();
  for (size_t i = 0; i < segs.size(); ++i) {
    const auto& g = segs[i];
    require(g.duration >= 0.0 && std::isfinite(g.duration), "segment " + std::to_string(i) + " has duration " +
                                                                  std::to_string(g.duration));
    require(g.p0.allFinite() && g.v0.allFinite() && g.u.allFinite(), "segment " + std::to_string(i) + " is not finite");
    if (i + 1 == segs.size()) break;
    const KinematicState e = g.end();
    require((e.p - segs[i + 1].p0).norm() <= 1e-6, "position jumps after segment " + std::to_string(i));
    require((e.v - segs[i + 1].v0).norm() <= 1e-6, "velocity jumps after segment " + std::to_string(i));
  }
  const KinematicState end = res.trajectory.sample(res.trajectory.end_time());
  require(end.v.norm() <= 1e-6, "does not end at rest (goal velocity is zero): |v| = " + std::to_string(end.v.norm()));
  std::ostringstream m;
  m << segs.size() << " segments, " << res.trajectory.duration() << " s, ends " << (end.p - r.goal).norm()
    << " m from the goal";
  return m.str();
}

std::string stays_in_bounds(ConformanceSubject& s) {
  double d_min = 0;
  PlanRequest r;
  const PlanResult res = usable_doorway_plan(s, &d_min, &r);
  for (double t = res.trajectory.start_time(); t <= res.trajectory.end_time() + 1e-9; t += 0.01) {
    const Vec3 p = res.trajectory.sample(t).p;
    require(r.bounds.contains(p), "leaves the bounds at t = " + std::to_string(t) + ", at " + str(p));
  }
  return "";
}

std::string keeps_d_min(ConformanceSubject& s) {
  double d_min = 0;
  PlanRequest r;
  const PlanResult res = usable_doorway_plan(s, &d_min, &r);
  double closest = std::numeric_limits<double>::infinity();
  for (double t = res.trajectory.start_time(); t <= res.trajectory.end_time() + 1e-9; t += 0.01) {
    const Vec3 p = res.trajectory.sample(t).p;
    const double d = r.map->distance(p);
    closest = std::min(closest, d);
    require(d >= d_min - 1e-6, "comes within " + std::to_string(d) + " m of the map at t = " + std::to_string(t) +
                                   " (" + str(p) + "), d_min is " + std::to_string(d_min));
  }
  return "closest " + std::to_string(closest) + " m, d_min " + std::to_string(d_min);
}

}  // namespace

void add_planning_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"planning.start_in_obstacle.returns_status",
                 "a start inside an obstacle: a status, no exception; a usable answer leaves it without going deeper", true,
                 start_in_obstacle});
  out.push_back({"planning.goal_in_obstacle.returns_status", "a goal inside an obstacle: InvalidGoal, no exception", true,
                 goal_in_obstacle});
  out.push_back({"planning.goal_outside_bounds.returns_status", "a goal outside the bounds: InvalidGoal, no exception",
                 true, goal_outside_bounds});
  out.push_back({"planning.nan_request.returns_status",
                 "NaN in the start (position, velocity): InvalidStart; in the goal: InvalidGoal; no exception", true,
                 nan_request});
  out.push_back({"planning.empty_map.returns_status", "an empty map: a usable trajectory, no exception", true, empty_map});
  out.push_back({"planning.time_budget.within_1_5x", "plan() returns within 1.5x request.time_budget of compute", true,
                 time_budget});
  out.push_back({"planning.fixed_charge.deterministic",
                 "with request.deterministic the same request gives the same trajectory, bit for bit", true,
                 fixed_charge_deterministic});
  out.push_back({"planning.trajectory.starts_at_request",
                 "a usable trajectory starts at the request's start_time, position and velocity", true, starts_at_request});
  out.push_back({"planning.trajectory.continuous",
                 "a usable trajectory is continuous in position and velocity and ends at rest", true, continuous});
  out.push_back({"planning.trajectory.in_bounds", "a usable trajectory stays inside request.bounds", true, stays_in_bounds});
  out.push_back({"planning.trajectory.keeps_d_min", "a usable trajectory keeps the plugin's d_min from the map", true,
                 keeps_d_min});
}

}  // namespace kestrel::testing
