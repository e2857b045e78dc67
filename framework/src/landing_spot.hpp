#pragma once
// Where a landing comes down. The paper's landing descends where the vehicle
// is, which over a container, a slab of rubble or a table is a landing on
// it: the body touches first (the realistic simulator showed both, as
// collisions). So before descending the vehicle looks down its column in the
// newest map and, when something is mapped in it, moves at its altitude to
// the nearest spot whose column is clear, along a clear straight line.
// Unknown space counts as clear, as it does for the planner.
#include <optional>

#include "kestrel/obstacle_map.hpp"

namespace kestrel {

struct LandingSpotConfig {
  double clearance = 0.5;      ///< m between the column (and the way there) and any obstacle centre
  double search_radius = 5.0;  ///< m, horizontally; 0: always straight down
  double step = 0.5;           ///< m between candidate rings
};

/// Is the column from p down to ground_z + clearance (the floor's own voxels
/// are below it) clear of the map's obstacles by `clearance`?
bool column_clear(const ObstacleMap& map, const Vec3& p, double ground_z, double clearance);

/// p itself when its column is clear; else the nearest candidate (rings of
/// `step`, each point's column clear and the horizontal line from p to it
/// clear) at p's altitude; nullopt when none lies within search_radius.
std::optional<Vec3> find_landing_spot(const ObstacleMap& map, const Vec3& p, double ground_z,
                                      const LandingSpotConfig& cfg);

}  // namespace kestrel
