#pragma once
// Where a landing comes down. The paper's landing descends where the vehicle
// is, which over a container, a slab of rubble or a table is a landing on
// it: the body touches first (the realistic simulator showed both, as
// collisions). So before descending the vehicle looks down its column in the
// newest map and, when something is mapped in it, moves at its altitude to
// the nearest spot whose column is clear, along a clear straight line.
// Unknown space counts as clear, as it does for the planner.
#include <limits>
#include <optional>
#include <string>

#include "kestrel/obstacle_map.hpp"

namespace kestrel {

struct LandingSpotConfig {
  double clearance = 0.5;      ///< m between the column (and the way there) and any obstacle centre
  double search_radius = 5.0;  ///< m, horizontally; 0: always straight down
  double step = 0.5;           ///< m between candidate rings
  /// s the move to the spot may take: a vehicle that cannot get there (a
  /// wind it cannot beat, a way the map closed) comes down where it is
  /// rather than hover until its battery is gone. 0: no limit.
  double relocate_timeout = 20.0;
};

/// Is the column from p down to ground_z + clearance (the floor's own voxels
/// are below it) clear of the map's obstacles by `clearance`?
bool column_clear(const ObstacleMap& map, const Vec3& p, double ground_z, double clearance);

/// The top of the first occupied voxel straight below p, within `depth`
/// (what a landing there would stand on); nullopt when the map has nothing
/// there.
std::optional<double> mapped_ground_below(const ObstacleMap& map, const Vec3& p, double depth);

/// The ground under p: its own column's (mapped_ground_below), else the
/// median of the columns' around it on rings out to `radius` (each at
/// least a voxel below p: a wall beside it is no floor), when a quarter of
/// the rings' columns have one: the LiDAR's blind cone and the map's self
/// filter hide the column of a vehicle low over the floor, not the floor a
/// metre or two around it. nullopt when neither says. (Once it stands on
/// the floor the grazing beams carve that out too: LandingGround.)
std::optional<double> mapped_ground_near(const ObstacleMap& map, const Vec3& p, double depth, double radius);

/// The floor a descent last had mapped under it (mapped_ground_near), held
/// while the vehicle stays within `radius` of where it was seen. Standing on
/// the floor, the LiDAR's grazing beams trace free space through the floor's
/// own voxels and carve them out of the map: tunnel seed 49 stood on it with
/// nothing mapped within 2 m and waited out land_timeout. What it saw on the
/// way down is still the floor.
class LandingGround {
 public:
  explicit LandingGround(double radius) : radius_(radius) {}
  /// The ground `seen` now at horizontal position xy, else the one held.
  std::optional<double> update(const std::optional<double>& seen, const Eigen::Vector2d& xy);
  void reset() { held_.reset(); }

 private:
  struct Seen {
    double z;
    Eigen::Vector2d xy;
  };
  double radius_;
  std::optional<Seen> held_;
};

/// p itself when its column is clear; else the nearest candidate (rings of
/// `step`, each point's column clear and the horizontal line from p to it
/// clear) at p's altitude; nullopt when none lies within search_radius.
std::optional<Vec3> find_landing_spot(const ObstacleMap& map, const Vec3& p, double ground_z,
                                      const LandingSpotConfig& cfg);

/// One landing's way down, in two phases: relocating (the move to the spot at
/// the landing's altitude) until the vehicle is over the spot, then the
/// descent. A gust that pushes the descending vehicle off the spot does not
/// bring it back up: the phase never goes back.
class LandingApproach {
 public:
  explicit LandingApproach(const LandingSpotConfig& cfg) : cfg_(cfg) {}
  /// The landing's waypoint. Its first call of a landing chooses the spot once
  /// (find_landing_spot from `from`, or `from` itself when no column is clear) and,
  /// when the spot is not straight below `from`, returns the reason in `note`.
  /// `at`: where the vehicle is now; `now`: the flight clock (NaN: no
  /// relocation timeout). Past relocate_timeout the descent starts where the
  /// vehicle is, with the reason in `note`.
  Vec3 waypoint(const ObstacleMap& map, const Vec3& from, const Vec3& at, double ground_z, std::string* note,
                double now = std::numeric_limits<double>::quiet_NaN());
  /// Not landing (any more): the next landing looks again.
  void forget() {
    spot_.reset();
    relocating_ = false;
    relocating_since_ = std::numeric_limits<double>::quiet_NaN();
  }
  /// On the way to the spot, not yet descending.
  bool relocating() const { return relocating_; }

 private:
  static constexpr double kOverSpot = 0.3;  ///< m, horizontally: over the spot, the descent starts
  LandingSpotConfig cfg_;
  std::optional<Vec3> spot_;  ///< where this landing comes down (and its altitude until over it)
  bool relocating_ = false;
  double relocating_since_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace kestrel
