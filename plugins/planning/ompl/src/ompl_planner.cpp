#include "kestrel/ompl_planning/ompl_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "planner_internal.hpp"

namespace kestrel::ompl_planning {

OmplAlgorithm parse_algorithm(const std::string& n) {
  if (n == "rrtconnect") return OmplAlgorithm::RRTConnect;
  if (n == "rrtstar") return OmplAlgorithm::RRTstar;
  if (n == "informed_rrtstar") return OmplAlgorithm::InformedRRTstar;
  if (n == "bitstar") return OmplAlgorithm::BITstar;
  if (n == "sst") return OmplAlgorithm::SST;
  throw std::invalid_argument("ompl planner: unknown algorithm '" + n +
                              "' (choose rrtconnect, rrtstar, informed_rrtstar, bitstar, sst)");
}

const char* to_string(OmplAlgorithm a) {
  switch (a) {
    case OmplAlgorithm::RRTConnect: return "rrtconnect";
    case OmplAlgorithm::RRTstar: return "rrtstar";
    case OmplAlgorithm::InformedRRTstar: return "informed_rrtstar";
    case OmplAlgorithm::BITstar: return "bitstar";
    case OmplAlgorithm::SST: return "sst";
  }
  return "?";
}

const char* to_string(OmplStatus s) {
  switch (s) {
    case OmplStatus::Exact: return "exact";
    case OmplStatus::Approximate: return "approximate";
    case OmplStatus::InvalidStart: return "invalid_start";
    case OmplStatus::InvalidGoal: return "invalid_goal";
    case OmplStatus::Timeout: return "timeout";
  }
  return "?";
}

void OmplConfig::validate() const {
  auto req = [](bool ok, const std::string& m) {
    if (!ok) throw std::invalid_argument("ompl planner config: " + m);
  };
  req(std::isfinite(d_min) && d_min >= 0.0, "d_min must be >= 0");
  req(std::isfinite(v_max) && v_max > 0.0, "v_max must be > 0");
  req(std::isfinite(a_max) && a_max > 0.0, "a_max must be > 0");
  req(check_resolution > 0.0 && check_resolution <= 0.25, "check_resolution must be in (0, 0.25] m (25 cm voxels)");
  req(bounds_margin > 0.0, "bounds_margin must be > 0");
  req(simplify_fraction >= 0.0 && simplify_fraction < 1.0, "simplify_fraction must be in [0, 1)");
  req(goal_tolerance > 0.0, "goal_tolerance must be > 0");
  req(std::isfinite(corner_margin) && corner_margin >= 0.0, "corner_margin must be >= 0");
  req(goal_velocity_tolerance > 0.0, "goal_velocity_tolerance must be > 0");
  req(std::isfinite(time_limit) && time_limit >= 0.0, "time_limit must be >= 0 (0: the request's budget)");
  req(propagation_step > 0.0 && propagation_step * v_max <= 0.25, "propagation_step * v_max must be <= 0.25 m");
}

OmplPlanner::OmplPlanner(const OmplConfig& cfg) : cfg_(cfg) { cfg_.validate(); }

OmplResult OmplPlanner::plan(const OmplRequest& req) const {
  const auto t0 = std::chrono::steady_clock::now();
  OmplResult res;
  auto finish = [&](OmplStatus s, const std::string& why) {
    res.status = s;
    res.reason = why;
    if (s != OmplStatus::Exact && s != OmplStatus::Approximate) res.trajectory = Trajectory();
    res.plan_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  if (!req.map) return finish(OmplStatus::InvalidStart, "no obstacle map given");
  if (!req.start_position.allFinite() || !req.start_velocity.allFinite())
    return finish(OmplStatus::InvalidStart, "start state is not finite");
  if (!req.goal.allFinite()) return finish(OmplStatus::InvalidGoal, "goal is not finite");
  if (!req.bounds.contains(req.start_position)) return finish(OmplStatus::InvalidStart, "start is outside the bounds");
  if (!req.bounds.contains(req.goal)) return finish(OmplStatus::InvalidGoal, "goal is outside the bounds");
  const double dg = req.map->distance(req.goal);
  if (dg < cfg_.d_min) {
    std::ostringstream s;
    s << "goal is " << dg << " m from an obstacle, inside d_min = " << cfg_.d_min << " m";
    return finish(OmplStatus::InvalidGoal, s.str());
  }
  OmplRequest capped = req;
  if (cfg_.time_limit > 0.0) capped.time_budget = std::min(req.time_budget, cfg_.time_limit);
  detail::Outcome o =
      kinodynamic(cfg_.algorithm) ? detail::plan_kinodynamic(cfg_, capped) : detail::plan_geometric(cfg_, capped);
  res.trajectory = std::move(o.trajectory);
  res.iterations = o.iterations;
  res.path_length = o.path_length;
  return finish(o.status, o.reason);
}

}  // namespace kestrel::ompl_planning
