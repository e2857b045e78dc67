// Geometric baselines: a collision-free polyline at clearance d_min, shortened
// by OMPL's PathSimplifier, then flown through its corners (corner_blend.cpp).
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>

#include "planner_internal.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace kestrel::ompl_planning::detail {

Box planning_box(const OmplConfig& cfg, const OmplRequest& req) {
  Box b = req.bounds;
  const Vec3 lo = req.start_position.cwiseMin(req.goal) - Vec3::Constant(cfg.bounds_margin);
  const Vec3 hi = req.start_position.cwiseMax(req.goal) + Vec3::Constant(cfg.bounds_margin);
  b.min = b.min.cwiseMax(lo);
  b.max = b.max.cwiseMin(hi);
  return b;
}

ob::RealVectorBounds position_bounds(const Box& b) {
  ob::RealVectorBounds r(3);
  for (int i = 0; i < 3; ++i) {
    r.setLow(static_cast<unsigned>(i), b.min[i]);
    r.setHigh(static_cast<unsigned>(i), b.max[i]);
  }
  return r;
}

bool position_valid(const ObstacleMap& map, const Box& box, double d, const Vec3& p) {
  return box.contains(p) && map.distance(p) >= d;
}

bool keeps_clearance(const Trajectory& t, const ObstacleMap& map, const Box& bounds, double d, double step) {
  double v = 1e-3;
  for (const auto& s : t.segments()) v = std::max({v, s.v0.norm(), s.end().v.norm()});
  const double dt = step / v;
  for (double tt = t.start_time();; tt += dt) {
    const double at = std::min(tt, t.end_time());
    if (!position_valid(map, bounds, d, t.sample(at).p)) return false;
    if (at >= t.end_time()) return true;
  }
}

bool braking_segment(const Vec3& p0, const Vec3& v0, double a_max, TrajectorySegment* s) {
  const double speed_axis = v0.cwiseAbs().maxCoeff();
  if (speed_axis < 1e-9) return false;
  // All axes stop together: the largest axis brakes at a_max, the others proportionally.
  s->duration = speed_axis / a_max;
  s->p0 = p0;
  s->v0 = v0;
  s->u = -v0 / s->duration;
  return true;
}

Outcome plan_geometric(const OmplConfig& cfg, const OmplRequest& req) {
  Outcome out;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(cfg.seed);
  const Box box = planning_box(cfg, req);
  const double d_ok = inflated(cfg.d_min, cfg.check_resolution);

  // A moving start keeps flying straight along its velocity: the polyline's
  // first leg, up to twice its braking distance when that is clear (so the
  // first corner can be flown through), its braking distance otherwise.
  const Vec3 p0 = req.start_position, v0 = req.start_velocity;
  Vec3 p_start = p0;
  const double speed0 = v0.norm();
  auto line_clear = [&](const Vec3& a, const Vec3& b) {
    const int n = static_cast<int>(std::ceil((b - a).norm() / cfg.check_resolution)) + 1;
    for (int i = 0; i <= n; ++i)
      if (!position_valid(*req.map, box, d_ok, a + (b - a) * (static_cast<double>(i) / n))) return false;
    return true;
  };
  if (speed0 > 1e-9) {
    const Vec3 dir = v0 / speed0;
    const double brake = speed0 * speed0 * dir.cwiseAbs().maxCoeff() / (2 * cfg.a_max);
    if (!line_clear(p0, p0 + dir * brake)) {
      out.status = OmplStatus::InvalidStart;
      out.reason = "braking from the start velocity comes closer than d_min";
      return out;
    }
    // Not beyond the goal's foot on that line (no overshoot and return near the goal).
    const double run = std::clamp((req.goal - p0).dot(dir), brake, 2 * brake);
    p_start = p0 + dir * (line_clear(p0, p0 + dir * run) ? run : brake);
  }
  if (!position_valid(*req.map, box, d_ok, p_start)) {
    out.status = OmplStatus::InvalidStart;
    out.reason = "start is inside d_min of an obstacle (geometric planners need a valid start)";
    return out;
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  space->setBounds(position_bounds(box));
  og::SimpleSetup ss(space);
  const ObstacleMap& map = *req.map;
  // The polyline keeps corner_margin more than d_min (tapering to none at its
  // ends, where start and goal may be closer): room for the corner blends to
  // cut inside the corners at speed.
  const Vec3 g = req.goal;
  const double margin = cfg.corner_margin;
  ss.setStateValidityChecker([&map, box, d_ok, margin, p_start, g](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    const Vec3 p(v->values[0], v->values[1], v->values[2]);
    return position_valid(map, box, d_ok + std::min({margin, (p - p_start).norm(), (p - g).norm()}), p);
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(cfg.check_resolution / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  for (unsigned i = 0; i < 3; ++i) {
    start[i] = p_start[static_cast<int>(i)];
    goal[i] = req.goal[static_cast<int>(i)];
  }
  ss.setStartAndGoalStates(start, goal, 1e-3);
  auto si = ss.getSpaceInformation();
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  switch (cfg.algorithm) {
    case OmplAlgorithm::RRTstar: ss.setPlanner(std::make_shared<og::RRTstar>(si)); break;
    case OmplAlgorithm::InformedRRTstar: ss.setPlanner(std::make_shared<og::InformedRRTstar>(si)); break;
    case OmplAlgorithm::BITstar: ss.setPlanner(std::make_shared<og::BITstar>(si)); break;
    default: ss.setPlanner(std::make_shared<og::RRTConnect>(si)); break;
  }
  const double budget = req.time_budget * (1.0 - cfg.simplify_fraction);
  const ob::PlannerStatus st = req.iteration_budget > 0
                                   ? ss.solve(iteration_limit(static_cast<int64_t>(
                                         static_cast<double>(req.iteration_budget) * (1.0 - cfg.simplify_fraction))))
                                   : ss.solve(budget);
  ob::PlannerData data(si);
  ss.getPlanner()->getPlannerData(data);
  out.iterations = static_cast<int64_t>(data.numVertices());
  if (st != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveExactSolutionPath()) {
    out.status = OmplStatus::Timeout;
    out.reason = std::string("no exact solution within the budget (") + st.asString() + ")";
    return out;
  }
  if (cfg.simplify_fraction > 0.0) {
    if (req.iteration_budget > 0)
      ss.simplifySolution(iteration_limit(
          static_cast<int64_t>(static_cast<double>(req.iteration_budget) * cfg.simplify_fraction)));
    else
      ss.simplifySolution(req.time_budget * cfg.simplify_fraction);
  }
  const og::PathGeometric& path = ss.getSolutionPath();
  std::vector<Vec3> wp{p0};
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    wp.emplace_back(v->values[0], v->values[1], v->values[2]);
  }
  out.path_length = path.length();
  // Fly through the corners; a blend stays near the checked polyline (within
  // its margin, or half of d_min) and is checked at d_min (inflated for the check step).
  CornerLimits lim;
  lim.v_max = cfg.v_max;
  lim.a_max = cfg.a_max;
  lim.max_deviation = std::max({cfg.corner_margin, 0.5 * cfg.d_min, cfg.check_resolution});
  lim.check_step = cfg.check_resolution;
  auto clear = [&](const Vec3& p) { return position_valid(map, box, d_ok, p); };
  out.trajectory = corner_blended(wp, v0, lim, clear, req.start_time);
  // Every sample of the result at the plugin's clearance; should a blend slip
  // through, the vehicle stops at every corner instead (exactly the polyline).
  if (!keeps_clearance(out.trajectory, map, req.bounds, cfg.d_min, cfg.check_resolution)) {
    lim.max_deviation = 0.0;
    out.trajectory = corner_blended(wp, v0, lim, clear, req.start_time);
    if (!keeps_clearance(out.trajectory, map, req.bounds, cfg.d_min, cfg.check_resolution)) {
      out.status = OmplStatus::Timeout;
      out.reason = "the time-parameterised path comes closer than d_min";
      out.trajectory = Trajectory();
      return out;
    }
  }
  out.status = OmplStatus::Exact;
  return out;
}

}  // namespace kestrel::ompl_planning::detail
