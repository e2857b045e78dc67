#pragma once
// The bucket-grid obstacle map: what voxel_window and octomap hand out as
// their snapshot. A library of its own (Kestrel::obstacle_grid), apart from
// what every plugin links (Kestrel::plugin): its AVX-512 walk is chosen at run
// time, and a plugin that does not build maps need not carry it.
#include <vector>

#include "kestrel/obstacle_map.hpp"

namespace kestrel {

/// The same answers as make_kdtree_obstacle_map (the same nearest centre up
/// to ties, hence the same distances), from a bucket grid over the centres:
/// cheaper to build and to ask (framework/obstacle_grid/src/obstacle_map_grid.cpp).
/// Throws std::invalid_argument for a non-finite centre.
ObstacleMapPtr make_grid_obstacle_map(std::vector<Vec3f> centres, double resolution, double stamp);

namespace detail {
/// The same grid walking its buckets without AVX-512, as on CPUs that lack
/// it (make_grid_obstacle_map picks the walk at run time): for the test that
/// both walks give the same answers.
ObstacleMapPtr make_portable_grid_obstacle_map(std::vector<Vec3f> centres, double resolution, double stamp);
}  // namespace detail

}  // namespace kestrel
