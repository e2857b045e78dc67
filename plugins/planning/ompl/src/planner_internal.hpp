#pragma once
// Internal: the OMPL problem set-ups shared by the geometric and kinodynamic baselines.
#include <memory>
#include <string>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorBounds.h>

#include "kestrel/ompl_planning/ompl_planner.hpp"

namespace kestrel::ompl_planning::detail {

struct Outcome {
  OmplStatus status = OmplStatus::Timeout;
  std::string reason;
  Trajectory trajectory;
  int64_t iterations = 0;
  double path_length = 0.0;
};

/// Finite planning box: the geofence, or start and goal grown by bounds_margin when the fence is open.
Box planning_box(const OmplConfig& cfg, const OmplRequest& req);
ompl::base::RealVectorBounds position_bounds(const Box& b);

/// d_min inflated so that no point obstacle comes closer than d_min between two checks `step` apart.
inline double inflated(double d_min, double step) { return d_min > 0 ? d_min + step * step / (8 * d_min) : 0.0; }

/// Valid positions: inside the box and at least d from every obstacle centre.
bool position_valid(const ObstacleMap& map, const Box& box, double d, const Vec3& p);

/// Every sample of t, at most `step` apart along it, inside bounds and at least d from every obstacle centre.
bool keeps_clearance(const Trajectory& t, const ObstacleMap& map, const Box& bounds, double d, double step);

/// A braking segment from v0 to rest at a_max (per axis, synchronised), or none if v0 = 0.
bool braking_segment(const Vec3& p0, const Vec3& v0, double a_max, TrajectorySegment* s);

/// Stops after `n` checks of the condition (OMPL's planners check it once per
/// iteration): a budget that never reads the clock, for bit-exact runs.
inline ompl::base::PlannerTerminationCondition iteration_limit(int64_t n) {
  auto count = std::make_shared<int64_t>(0);
  return ompl::base::PlannerTerminationCondition([count, n] { return ++*count > n; });
}

Outcome plan_geometric(const OmplConfig& cfg, const OmplRequest& req);
Outcome plan_kinodynamic(const OmplConfig& cfg, const OmplRequest& req);

}  // namespace kestrel::ompl_planning::detail
