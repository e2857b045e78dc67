#pragma once
// OMPL baselines for the planning slot: geometric planners (RRTConnect, RRT*,
// InformedRRT*, BIT*) on the lattice's clearance d_min, time-parameterised
// under the same v_max and a_max into a piecewise-constant-acceleration
// trajectory that flies through the corners, and a kinodynamic planner (ompl::control SST) on the
// double integrator with the same acceleration bounds. Only solutions in OMPL's goal region count.
#include <cstdint>
#include <functional>
#include <vector>
#include <string>

#include "kestrel/obstacle_map.hpp"
#include "kestrel/trajectory.hpp"

namespace kestrel::ompl_planning {

// KPIECE1 was tried and dropped: with a position projection (0.25-2 m cells),
// goal bias up to 0.5 and control durations of 5-50 steps it found no exact
// solution in 4 s on the double integrator where SST does.
enum class OmplAlgorithm { RRTConnect, RRTstar, InformedRRTstar, BITstar, SST };
/// Parses "rrtconnect", "rrtstar", "informed_rrtstar", "bitstar", "sst"; throws std::invalid_argument.
OmplAlgorithm parse_algorithm(const std::string& name);
const char* to_string(OmplAlgorithm a);
inline bool kinodynamic(OmplAlgorithm a) { return a == OmplAlgorithm::SST; }

struct OmplConfig {
  OmplAlgorithm algorithm = OmplAlgorithm::RRTConnect;
  double d_min = 1.0;             ///< clearance: states closer to an obstacle are invalid [m]
  double v_max = 1.0;             ///< speed limit (Euclidean; implies the per-axis limit) [m/s]
  double a_max = 2.0;             ///< acceleration limit per axis [m/s^2]
  double check_resolution = 0.1;  ///< motion checking step [m], below the 25 cm voxels
  double bounds_margin = 10.0;    ///< without a finite geofence: box around start and goal grown by this [m]
  double simplify_fraction = 0.1; ///< geometric: share of the budget for path simplification
  double corner_margin = 0.1;     ///< geometric: the path keeps d_min + this (room for corner blends) [m]
  double goal_tolerance = 0.5;    ///< kinodynamic: the goal region's |p - goal| [m] ...
  double goal_velocity_tolerance = 0.5;  ///< ... and |v| [m/s] there (then it brakes and hops onto the goal)
  double propagation_step = 0.1;  ///< kinodynamic: integration / checking step [s]
  uint32_t seed = 1;              ///< OMPL's RNG seed (deterministic runs)
  /// Caps each plan's compute time below the request's budget [s] (0: the budget).
  /// The asymptotically optimal planners use all the time they get, so an A/B
  /// run can grant them a fixed multiple of another planner's time.
  double time_limit = 0.0;
  void validate() const;          ///< throws std::invalid_argument naming the field
};

/// Approximate: kinodynamic only, a flyable trajectory that ends short of the
/// goal (the last hop onto it, or braking in the goal region, was blocked).
enum class OmplStatus { Exact, Approximate, InvalidStart, InvalidGoal, Timeout };
const char* to_string(OmplStatus s);

struct OmplRequest {
  double start_time = 0.0;
  Vec3 start_position = Vec3::Zero();
  Vec3 start_velocity = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  const ObstacleMap* map = nullptr;
  Box bounds;
  double time_budget = 1.0;
  /// > 0: stop after this many planner iterations (termination-condition
  /// checks) instead of by the clock, for bit-exact runs.
  int64_t iteration_budget = 0;
};

struct OmplResult {
  OmplStatus status = OmplStatus::Timeout;
  std::string reason;
  Trajectory trajectory;  ///< empty unless Exact or Approximate; at rest at its end (at the goal if Exact)
  double plan_time_s = 0.0;
  int64_t iterations = 0;   ///< states in the planner's data (tree size)
  double path_length = 0.0; ///< geometric path length [m]
};

class OmplPlanner {
 public:
  explicit OmplPlanner(const OmplConfig& cfg);  ///< validates cfg
  OmplResult plan(const OmplRequest& req) const;
  const OmplConfig& config() const { return cfg_; }

 private:
  OmplConfig cfg_;
};

/// Rest-to-rest trapezoidal velocity profile along each straight leg of a
/// polyline (stops at every corner), |v| <= v_max, |u_i| <= a_max.
Trajectory time_parameterise(const std::vector<Vec3>& waypoints, double v_max, double a_max, double start_time);

struct CornerLimits {
  double v_max = 1.0;          ///< |v| along the path [m/s]
  double a_max = 2.0;          ///< per axis [m/s^2], in the straights and the corner blends
  double max_deviation = 0.5;  ///< a corner blend stays this close to the polyline [m] (0: stop at every corner)
  double check_step = 0.1;     ///< corner blends are checked at samples this far apart [m]
};

/// Flies the polyline without stopping at its corners: each corner is rounded
/// by one constant-acceleration blend whose speed is bounded by the turn angle,
/// a_max and the blend's room, the straights get acceleration-limited profiles
/// from a backward and a forward pass (a path-velocity decomposition).
/// waypoints[0] is the start, moving at v_start along waypoints[1] - waypoints[0]
/// (the first leg must be long enough to brake from it); ends at rest at the
/// last waypoint. A blend with a sample `clear` refuses is cut shorter, and
/// after three tries the vehicle stops at that corner.
Trajectory corner_blended(const std::vector<Vec3>& waypoints, const Vec3& v_start, const CornerLimits& lim,
                          const std::function<bool(const Vec3&)>& clear, double start_time);

}  // namespace kestrel::ompl_planning
