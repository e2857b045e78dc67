#pragma once
// Where a goto goes when its goal cannot be planned to. An operator's goal
// beside a wall, or one the map has drifted onto (after 120 m of tunnel the
// mapped floor had risen 0.7 m, to within the planner's d_min of a goal
// 1.5 m up), is refused by every planner: the vehicle holds and lands
// short of it. Nav2's planners relax such a goal within a `tolerance`; so
// does this: the nearest point within the task's `relax` radius that keeps
// the planner's clearance and lies inside the planning bounds.
#include <optional>
#include <string>

#include "kestrel/obstacle_map.hpp"
#include "kestrel/types.hpp"

namespace kestrel {

struct GoalCheck {
  bool ok = true;
  std::string why;  ///< why not (for the log and the task's result)
};

/// Is `goal` at least `clearance` from the map's obstacles and inside `bounds`?
GoalCheck check_goal(const ObstacleMap& map, const Box& bounds, const Vec3& goal, double clearance);

/// The point nearest to `goal`, within `radius` of it, that passes
/// check_goal with `clearance` plus `margin` (so that the next map's
/// few new voxels do not refuse it again at once). The candidates are a
/// grid of `step` about the goal, searched nearest first; nullopt when none
/// passes.
std::optional<Vec3> relax_goal(const ObstacleMap& map, const Box& bounds, const Vec3& goal, double clearance,
                               double radius, double margin, double step);

}  // namespace kestrel
