#include "goal_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace kestrel {

namespace {
// The test alone, with no text: relax_goal asks it of hundreds of candidates.
bool goal_clear(const ObstacleMap& map, const Box& bounds, const Vec3& goal, double clearance) {
  return goal.allFinite() && bounds.contains(goal) && !(map.distance(goal) < clearance);
}
}  // namespace

GoalCheck check_goal(const ObstacleMap& map, const Box& bounds, const Vec3& goal, double clearance) {
  GoalCheck c;
  std::ostringstream os;
  os.precision(3);
  if (!goal.allFinite() || !bounds.contains(goal)) {
    c.ok = false;
    os << "outside the planning bounds";
  } else if (const double d = map.distance(goal); d < clearance) {
    c.ok = false;
    os << d << " m from an obstacle, inside the planner's clearance of " << clearance << " m";
  }
  c.why = os.str();
  return c;
}

std::optional<Vec3> relax_goal(const ObstacleMap& map, const Box& bounds, const Vec3& goal, double clearance,
                               double radius, double margin, double step) {
  if (!(radius > 0) || !(step > 0) || !goal.allFinite()) return std::nullopt;
  // Offsets on the grid inside the ball, nearest first; ties in a fixed
  // order, so that the same map gives the same goal.
  const int n = static_cast<int>(std::floor(radius / step));
  struct Offset {
    int i, j, k, r2;  // grid steps and their squared length
  };
  std::vector<Offset> offsets;
  const double limit = radius / step;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        const int r2 = i * i + j * j + k * k;
        if (r2 <= limit * limit + 1e-9) offsets.push_back({i, j, k, r2});
      }
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) { return a.r2 < b.r2; });
  for (const Offset& o : offsets) {
    const Vec3 p = goal + step * Vec3(o.i, o.j, o.k);
    if (goal_clear(map, bounds, p, clearance + margin)) return p;
  }
  return std::nullopt;
}

}  // namespace kestrel
