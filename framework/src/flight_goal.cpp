// The flight loop's goal relaxation (goal_relaxation.hpp): before each plan,
// a goal the planner would refuse is moved, within the goto's `relax`, to
// the nearest point it would not.
#include <cmath>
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
  const double clearance = planner_clearance();
  // The goal flown to now (asked for or moved before) stays while it keeps
  // its clearance: a goal that moves with every map discards every plan.
  if (check_goal(*map_, bounds, goal_, clearance).ok) return;
  const GoalCheck asked = check_goal(*map_, bounds, r->requested, clearance);
  std::ostringstream os;
  os.precision(3);
  os << "goal (" << r->requested.x() << ", " << r->requested.y() << ", " << r->requested.z() << ") ";
  if (asked.ok) {
    // The map cleared around the goal asked for (an obstacle was a phantom, or went): back to it.
    os << "is clear again: flying to it";
    mission_.move_goal(r->requested, {});  // no move
    goal_ = r->requested;
  } else {
    // Within a margin of half a voxel, the next map's new voxels do not refuse it again at once.
    const double res = map_->resolution();
    const double step = std::max(res / 2.0, r->radius / 10.0);
    const std::optional<Vec3> to = relax_goal(*map_, bounds, r->requested, clearance, r->radius, res / 2.0, step);
    os << "is " << asked.why;
    if (!to) {
      os << "; no point within relax = " << r->radius << " m is better: the planner is asked for it as it is";
      // Once per goal, not with every plan.
      if (unrelaxable_for_ && (*unrelaxable_for_ - r->requested).norm() < 1e-9) return;
      unrelaxable_for_ = r->requested;
    } else {
      os << ": flying to (" << to->x() << ", " << to->y() << ", " << to->z() << "), " << (*to - r->requested).norm()
         << " m from it (relax " << r->radius << " m)";
      mission_.move_goal(*to, asked.why);
      goal_ = *to;
    }
  }
  std::cerr << "\n[goal] t=" << std::fixed << t << " " << os.str() << "\n";
  record_log(rec_, t, "warn", "mission", os.str());
  observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "mission", os.str()); });
}

}  // namespace kestrel
