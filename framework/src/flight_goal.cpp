// The flight loop's goal relaxation (goal_relaxation.hpp): before each plan,
// a goal the planner would refuse is moved, within the goto's `relax`, to
// the nearest point it would not.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <utility>
#include <iostream>
#include <sstream>

#include "flight_loop.hpp"
#include "flight_records.hpp"
#include "goal_relaxation.hpp"

namespace kestrel {

double FlightLoop::planner_clearance() const {
  // The planning slot's convention (slots/planning.hpp): its `d_min`, else
  // a voxel's half-diagonal.
  const Params& p = cfg_.slots.at("planning").params;
  if (p.has("d_min")) return p.get_double("d_min");
  return std::sqrt(3.0) / 2.0 * (map_ ? map_->resolution() : 0.25);
}

void FlightLoop::move_refused_goal(double t, const Box& bounds) {
  const std::optional<MissionRunner::Relaxable> r = mission_.relaxable_goal();
  if (!r || !map_) return;
  // Only the current goto's own goal: on the tick a goto ends, goal_ may
  // still be the one before.
  const bool own = (goal_ - r->requested).norm() < 1e-9 || (r->moved && (goal_ - *r->moved).norm() < 1e-9);
  if (!own) return;
  const double clearance = planner_clearance();
  const double res = map_->resolution();
  // Half a voxel more than the clearance, so that the next map's new voxels
  // do not refuse the moved goal again at once, and the goal asked for
  // comes back only with the same margin (no flicker between the two).
  const double margin = res / 2.0;
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);  // centimetres: 111.625 must not print as 112
  os << "goal (" << r->requested.x() << ", " << r->requested.y() << ", " << r->requested.z() << ") ";
  if (!r->moved) {
    if (check_goal(*map_, bounds, r->requested, clearance).ok) return;  // the planner takes it
  } else if (check_goal(*map_, bounds, r->requested, clearance + margin).ok) {
    // The map cleared around the goal asked for (an obstacle was a phantom, or went): back to it.
    os << "is clear again: flying to it";
    mission_.move_goal(r->requested, {});
    goal_ = r->requested;
    return say_goal(t, os.str());
  } else if (check_goal(*map_, bounds, *r->moved, clearance).ok) {
    return;  // the move stays while it keeps its clearance: a goal that moves with every map discards every plan
  }
  const GoalCheck asked = check_goal(*map_, bounds, r->requested, clearance);
  if (asked.ok) {
    // The move is refused now, the goal asked for just passes: fly to it.
    os << "passes again, its move does not: flying to it";
    mission_.move_goal(r->requested, {});
    goal_ = r->requested;
    return say_goal(t, os.str());
  }
  // A move shorter than the clearance less a voxel's half-diagonal cannot
  // pass through a mapped surface to its far side: the candidate keeps the
  // clearance from every voxel, the goal asked for is within the move of it.
  const double radius = std::min(r->radius, clearance - std::sqrt(3.0) / 2.0 * res);
  const double step = std::max(res / 2.0, radius / 10.0);
  const std::optional<Vec3> to = relax_goal(*map_, bounds, r->requested, clearance, radius, margin, step);
  os << "is " << asked.why;
  if (!to) {
    os << "; no point within " << std::max(radius, 0.0) << " m of it (relax " << r->radius
       << " m) keeps it: the planner is asked for it as it is";
    mission_.move_goal(r->requested, {});  // a stale move is no better
    goal_ = r->requested;
    // Once per goto and goal, not with every plan.
    if (unrelaxable_ && unrelaxable_->first == r->task && (unrelaxable_->second - r->requested).norm() < 1e-9) return;
    unrelaxable_ = std::make_pair(r->task, r->requested);
  } else {
    os << ": flying to (" << to->x() << ", " << to->y() << ", " << to->z() << "), " << (*to - r->requested).norm()
       << " m from it (relax " << r->radius << " m)";
    mission_.move_goal(*to, asked.why);
    goal_ = *to;
  }
  say_goal(t, os.str());
}

void FlightLoop::say_goal(double t, const std::string& msg) {
  std::cerr << "\n[goal] t=" << std::fixed << std::setprecision(2) << t << " " << msg << "\n";
  record_log(rec_, t, "warn", "mission", msg);
  observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "mission", msg); });
}

}  // namespace kestrel
