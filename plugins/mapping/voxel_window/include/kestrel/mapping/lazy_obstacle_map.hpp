#pragma once
// An obstacle snapshot whose search structure is built on the first distance
// query. Mapping hands out a snapshot at every scan (10 Hz) but the planner
// replans at 1 Hz, so only the snapshots someone asks distances of pay for
// the build. The structure is the framework's bucket grid
// (make_grid_obstacle_map): the k-d tree's answers, cheaper to build and to ask.
#include <mutex>
#include <utility>
#include <vector>

#include "kestrel/obstacle_grid.hpp"

namespace kestrel {
namespace mapping {

class LazyObstacleMap final : public ObstacleMap {
 public:
  LazyObstacleMap(std::vector<Vec3f> centres, double resolution, double stamp)
      : centres_(std::move(centres)), resolution_(resolution), stamp_(stamp) {}

  double distance(const Vec3& p) const override { return index().distance(p); }
  bool nearest(const Vec3& p, Vec3* centre, double* dist) const override { return index().nearest(p, centre, dist); }
  const std::vector<Vec3f>& centres() const override { return centres_; }
  double resolution() const override { return resolution_; }
  double stamp() const override { return stamp_; }

 private:
  // Thread-safe: call_once lets concurrent first queries wait for one build.
  const ObstacleMap& index() const {
    std::call_once(built_, [this] { index_ = make_grid_obstacle_map(centres_, resolution_, stamp_); });
    return *index_;
  }

  std::vector<Vec3f> centres_;
  double resolution_;
  double stamp_;
  mutable std::once_flag built_;
  mutable ObstacleMapPtr index_;
};

}  // namespace mapping
}  // namespace kestrel
