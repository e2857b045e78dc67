#pragma once
// What mapping hands to planning: an immutable snapshot of the occupied voxel
// centres with a thread-safe nearest-obstacle query (paper 3.D/3.F). The planner
// asks distances; it never reaches into a map's internals.
#include <limits>
#include <memory>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel {

class ObstacleMap {
 public:
  virtual ~ObstacleMap() = default;

  /// Euclidean distance from p to the nearest obstacle centre, or +infinity
  /// when the map holds none. Must be safe to call from several threads.
  virtual double distance(const Vec3& p) const = 0;

  /// Nearest obstacle centre to p. Returns false when the map is empty.
  virtual bool nearest(const Vec3& p, Vec3* centre, double* dist) const = 0;

  /// Occupied voxel centres in the map frame.
  virtual const std::vector<Vec3f>& centres() const = 0;

  /// Voxel edge length, metres.
  virtual double resolution() const = 0;

  /// Time of the newest scan that went into this snapshot.
  virtual double stamp() const = 0;
};
using ObstacleMapPtr = std::shared_ptr<const ObstacleMap>;

/// The default snapshot: a k-d tree (nanoflann) over the centres.
/// Defined in libkestrel_plugin so every mapping plugin can hand one out;
/// the faster bucket grid is kestrel/obstacle_grid.hpp (Kestrel::obstacle_grid).
ObstacleMapPtr make_kdtree_obstacle_map(std::vector<Vec3f> centres, double resolution, double stamp);

/// An empty map (everything free), for start-up and tests.
ObstacleMapPtr make_empty_obstacle_map(double resolution = 0.25);

}  // namespace kestrel
