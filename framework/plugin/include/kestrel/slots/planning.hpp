#pragma once
#include "kestrel/obstacle_map.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/trajectory.hpp"

namespace kestrel {

/// Typed planner outcome (after ompl::base::PlannerStatus): the executive maps it to an action.
enum class PlanStatus {
  ExactSolution,        ///< reaches the goal
  ApproximateSolution,  ///< best partial result within the budget; flyable, ends short of the goal
  InvalidStart,         ///< start unusable (non-finite, outside bounds)
  InvalidGoal,          ///< goal inside an obstacle or outside bounds
  Timeout,              ///< nothing usable within the budget
  NoSolution,           ///< search space exhausted
  Error,                ///< internal failure (reason says)
};
const char* to_string(PlanStatus s);
inline bool usable(PlanStatus s) { return s == PlanStatus::ExactSolution || s == PlanStatus::ApproximateSolution; }

struct PlanRequest {
  double start_time = 0.0;   ///< absolute time of the start state
  KinematicState start;      ///< start position, velocity (and acceleration, ignored by 2nd-order planners)
  Vec3 goal = Vec3::Zero();  ///< goal position (goal velocity is zero)
  ObstacleMapPtr map;        ///< never null
  Box bounds;                ///< geofence: the trajectory stays inside
  double time_budget = 1.0;  ///< seconds of compute the planner may spend
  /// Fixed-charge simulation (timing.charge: fixed): the run must be bit-exact,
  /// so the planner must not stop by the clock. It spends the work that
  /// time_budget stands for on a reference machine (e.g. a number of expansions
  /// per second, a plugin parameter) instead, and the result depends on the
  /// request alone. A planner that cannot do so documents it.
  bool deterministic = false;
};

struct PlanStats {
  double plan_time_s = 0.0;  ///< compute time spent
  int64_t expansions = 0;    ///< search expansions (or planner iterations)
  double cost = 0.0;         ///< the planner's objective of the result
};

struct PlanResult {
  PlanStatus status = PlanStatus::Error;
  std::string reason;
  Trajectory trajectory;  ///< starts at request.start_time; empty unless usable(status)
  PlanStats stats;
};

/// Slot `planning`: plans a dynamically feasible trajectory (paper 3.F).
class KESTREL_API Planner : public Plugin {
 public:
  ~Planner() override;
  /// Plans from request.start to request.goal. Must return within about
  /// request.time_budget (the conformance suite allows 1.5x in CPU time);
  /// never throws for a bad request (returns a status):
  /// - NaN in the start: InvalidStart; in the goal: InvalidGoal (NaN is outside any bounds).
  /// - A start inside an obstacle: InvalidStart, another unusable status, or a
  ///   trajectory that leaves it without going deeper.
  /// - An empty map: a usable trajectory.
  /// A usable trajectory starts at request.start_time with the start's
  /// position and velocity, is continuous in both, ends at rest, stays inside
  /// request.bounds and keeps the plugin's clearance: by convention its
  /// parameter `d_min`, distance() to the map's obstacles (without one, a
  /// voxel's half-diagonal, sqrt(3)/2 of the map's resolution: clear of every
  /// occupied voxel).
  virtual PlanResult plan(const PlanRequest& request) = 0;
};

}  // namespace kestrel
