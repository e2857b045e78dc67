#pragma once
// A world as plain data: what a world YAML (configs/worlds/*.yaml) or the
// random-world generator describes, before it is turned into a ray-castable
// scene (world.hpp). ENU map frame, metres, radians.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::sim {

/// A solid box, optionally turned about the vertical axis.
struct BoxSpec {
  Vec3 center = Vec3::Zero();
  Vec3 size = Vec3::Ones();  ///< full edge lengths (x, y, z) before the yaw
  double yaw = 0.0;          ///< rad, about +z
};

/// A solid vertical cylinder standing on z = base.z().
struct CylinderSpec {
  Vec3 base = Vec3::Zero();  ///< centre of the bottom face
  double radius = 0.5;
  double height = 1.0;
};

/// A rectangular hole in a wall: a door, a gate, a window.
struct WallOpening {
  double offset = 0.0;  ///< distance of the opening's centre from the wall's `from` end, along the wall
  double width = 1.0;
  double bottom = 0.0;  ///< above the wall's base
  double top = 2.0;     ///< above the wall's base
};

/// A straight vertical wall segment with openings; decomposed into boxes.
struct WallSpec {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::UnitX();
  double base = 0.0;  ///< z of the wall's foot
  double height = 3.0;
  double thickness = 0.2;
  std::vector<WallOpening> openings;
};

/// A triangle mesh (from PLY/OBJ/STL), already placed in the map frame.
struct MeshSpec {
  std::string file;  ///< where it came from, for messages
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
  /// Terrain: the vehicle rests on it (the simulator's ground under the gear
  /// is its height there), the collision check treats it as the ground plane,
  /// and a LiDAR hit on it is a ground hit.
  bool ground = false;
};

/// The generator a world came from (world_generator.hpp). A generated world
/// of meshes is written to YAML as this reference, not as its triangles; the
/// reader regenerates it, which the generator's determinism makes exact.
struct GeneratorRef {
  std::string kind;   ///< a world_kind_names() entry
  uint64_t seed = 0;
  Vec3 size = Vec3(30, 20, 8);  ///< length, width, height, m
  double density = 0.5;        ///< 0..1
};

/// A volume of smoke or dust (issue 23): no obstacle to fly into, but to a
/// LiDAR it returns beams early and attenuates the ones that pass. An
/// axis-aligned box in the map frame.
struct SmokeSpec {
  Box region;
  /// 1/m: rate of early returns along a beam inside it; a beam crossing L
  /// metres returns from the smoke with probability 1 - exp(-rate L), at an
  /// exponentially distributed depth. Light smoke 0.05, dense 0.5.
  double return_rate = 0.1;
  /// 1/m: extinction of the beam's power; a target behind L metres of smoke
  /// returns exp(-2 extinction L) of its power (there and back).
  double extinction = 0.05;
};

/// A glass pane (issue 23): solid to the vehicle, but a LiDAR beam passes
/// through it, only a share `reflectance` of the beams returning from it.
/// The map built from the LiDAR therefore misses most of it.
struct GlassSpec {
  BoxSpec pane;               ///< a thin box
  double reflectance = 0.1;   ///< share of the beams that return from the glass
};

/// A timed waypoint of a moving actor: where its foot centre is at time t.
struct ActorWaypoint {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
};

/// A moving vertical cylinder (a walking person is 0.3 m x 1.8 m). Moves
/// linearly between timed waypoints, stands at the first before it and at
/// the last after it.
struct ActorSpec {
  std::string name;
  double radius = 0.3;
  double height = 1.8;
  std::vector<ActorWaypoint> waypoints;  ///< strictly increasing t, at least one

  /// Foot centre at time t.
  Vec3 position_at(double t) const;
};

struct WorldSpec {
  std::string name;
  std::string source;  ///< file it was loaded from ("" if generated)
  bool has_ground = true;
  double ground_z = 0.0;
  /// The region the vehicle may fly in (geofence); also bounds the ground plane.
  Box bounds{Vec3(-50, -50, -1), Vec3(50, 50, 20)};
  /// base_link at take-off: resting on the ground (z is the ground height;
  /// the simulator adds the landing-gear height).
  Pose start;
  /// Named reference poses (e.g. observation poses on a facade) for mission
  /// authors; the mission decides what is a target.
  std::map<std::string, Pose> poses;
  std::vector<BoxSpec> boxes;
  std::vector<CylinderSpec> cylinders;
  std::vector<WallSpec> walls;
  std::vector<MeshSpec> meshes;
  std::vector<ActorSpec> actors;
  std::vector<SmokeSpec> smoke;
  std::vector<GlassSpec> glass;
  /// A generated world's advice to the mission that flies it: the highest
  /// the vehicle should plan (m), under a roof that a LiDAR below it sees only
  /// overhead. Without it the planner, to which unseen space is free, plans
  /// over the walls through the roof. Not part of the world file.
  std::optional<double> flight_ceiling;
  /// Set by the generator: how to make this world again.
  std::optional<GeneratorRef> generated;
};

/// Checks sizes, finiteness, bounds and actor waypoint order; throws
/// std::invalid_argument naming the world and the bad element. World's
/// constructor calls it.
void validate(const WorldSpec& spec);

/// The boxes a wall with openings is made of (pieces left, right, above and
/// below every opening). Throws std::invalid_argument for openings that
/// overlap or leave the wall.
std::vector<BoxSpec> wall_boxes(const WallSpec& wall);

}  // namespace kestrel::sim
