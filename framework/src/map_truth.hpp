#pragma once
// How much of the obstacle map is not there (issue 23, item 7): the share of
// occupied voxels whose centre lies farther than two voxels from every true
// surface. Smoke's early returns, the airframe's own returns, mixed pixels
// and odometry jumps all show up here; the collision count alone says only
// whether the planner happened to be fooled. Measured against the
// simulator's geometry, so it exists only where the hardware has a truth
// with geometry; plugins never see it.
#include <cstddef>
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/ground_truth.hpp"
#include "kestrel/obstacle_map.hpp"

namespace kestrel {

struct MapTruthSample {
  size_t checked = 0;        ///< occupied voxels looked at (evenly thinned to a cap)
  size_t phantoms = 0;       ///< of those, farther than two voxels from any surface
  size_t near_checked = 0;   ///< occupied voxels within kNearRadius of the vehicle
  size_t near_phantoms = 0;  ///< of those, phantoms: the ones a plan or the guard meets
};

/// Checks up to `cap` voxels of the map (all of them near the vehicle, up to
/// `cap` more), each moved by T_world_map (the odometry's current error: a
/// map drifted with the odometry is consistent with what the vehicle sees,
/// and the ATE measures the drift). The threshold is two voxel edges: a
/// voxel holding a surface has its centre within 0.87 of an edge of it, and
/// the rest is room for the drift since the voxel was seen. `vehicle` is in
/// the world frame.
MapTruthSample check_map_truth(const ObstacleMap& map, const GroundTruthSource& truth, const Iso3& T_world_map,
                               const Vec3& vehicle, size_t cap = 2000);

/// The samples of a flight, for summary.json.
class MapTruthMetric {
 public:
  static constexpr double kNearRadius = 5.0;  ///< m: where a phantom is in the planner's way within a few seconds
  static constexpr double kPeriod = 2.0;      ///< s between checks
  /// True when a check is due at t (and marks it done).
  bool due(double t);
  void add(const MapTruthSample& s);
  Json summary() const;

 private:
  double last_ = -1e9;
  std::vector<double> share_, near_share_;
  size_t max_near_phantoms_ = 0;
};

}  // namespace kestrel
