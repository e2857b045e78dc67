#pragma once
// What the conformance cases feed the plugins: synthetic scenes built here
// (no simulator: the suite is installed with the framework alone) and real
// clouds read from ../shared/real-lidar.
#include <string>
#include <vector>

#include "kestrel/ground_truth.hpp"
#include "kestrel/obstacle_map.hpp"
#include "kestrel/types.hpp"

namespace kestrel::testing::scenes {

/// A sweep of a spinning 32-beam LiDAR (+-25 deg, 720 columns, 0.1 s) at
/// `sensor` (its pose in the room) inside a 14 x 10 x 4 m room with two
/// pillars and a crate: every direction of motion is constrained. Point
/// times follow the firing order; the sensor holds still during the sweep.
Scan room_scan(const Iso3& sensor, double stamp, uint64_t seq);

/// Voxel centres (25 cm) of a 20 m wall at x = 0, 6 m high, with a door 3 m
/// wide and 3 m high at y = 0, over a ground plane at z = 0.
ObstacleMapPtr wall_with_door();
/// A closed box shell around `centre` (half-width 1.5 m) on the ground: its inside is unreachable.
ObstacleMapPtr sealed_box(const Vec3& centre);

/// A scan for a map: from `origin`, returns on the plane x = origin.x + range
/// over a window of half-widths (hy, hz) around the origin's y and z, 5 cm apart.
RegisteredScan wall_scan(const Vec3& origin, double range, double hy, double hz, double t);

/// The points (x, y, z) of a PCD file with float fields x, y and z, ASCII or
/// binary (not binary_compressed). Throws std::runtime_error naming the file
/// and the field or header line at fault.
std::vector<Vec3f> read_pcd_xyz(const std::string& path);

/// A vehicle at rest at the origin, for plugins that need the simulator's
/// truth (kNeedsGroundTruth): no geometry, no collisions.
class RestingTruth final : public GroundTruthSource {
 public:
  TruthState truth() const override { return {}; }
  TruthState truth_at(double t) const override {
    TruthState s;
    s.t = t;
    return s;
  }
  double clearance() const override { return 1e9; }
  int collisions() const override { return 0; }
};

}  // namespace kestrel::testing::scenes
