#pragma once
// Seeded random worlds for test campaigns: the same (kind, seed, params)
// always gives the same world.
#include <cstdint>
#include <string>
#include <vector>

#include "kestrel/sim/world_spec.hpp"

namespace kestrel::sim {

enum class WorldKind {
  ClutteredHall,  ///< a closed hall with shelves, pillars and crates, entered by a gate
  PillarForest,   ///< an open area densely set with cylinders of varied radius
  Rooms,          ///< a grid of rooms joined by doors
  // Worlds of meshes (issue 23): the seed's own disaster sites, built as
  // triangles through the mesh path so that nothing is an axis-aligned box.
  Rubble,         ///< a collapsed building: tilted slabs, broken walls, voids, debris on rough ground
  ForestYard,     ///< rough terrain with rocks and trees whose foliage gives sparse returns
  Tunnel,         ///< a long smooth tunnel: LiDAR odometry is degenerate along its axis
  SmokeHall,      ///< the paper's indoor hall as meshes, filled with smoke
};

/// The kinds by name, as campaigns and world files spell them.
const std::vector<std::string>& world_kind_names();
/// The kind called `name`; throws std::invalid_argument listing the names.
WorldKind world_kind(const std::string& name);
const std::string& name_of(WorldKind kind);

struct GeneratorParams {
  double length = 30.0;    ///< x extent, m
  double width = 20.0;     ///< y extent, m
  double height = 8.0;     ///< hall / room height, m
  double density = 0.5;    ///< 0..1, how much clutter
  /// Doors between rooms, m, 3 m high: the paper's planner keeps d_min = 1 m
  /// from every obstacle voxel (25 cm), so a door must be wider than 2.25 m.
  double door_width = 2.8;
  double gate_width = 4.0; ///< the hall's gate, m
  /// Free radius kept around the start and the goal so that both are reachable.
  double keep_free = 2.0;
};

/// A random world of the given kind. The start pose is on the ground and
/// collision-free; spec.poses["goal"] is a free pose on the far side.
/// Throws std::invalid_argument for non-positive sizes or density outside [0, 1].
/// The result's `generated` says how to make it again.
WorldSpec generate_world(WorldKind kind, uint64_t seed, const GeneratorParams& params = {});

/// The world a reference names (size and density from it, the other
/// parameters at their defaults).
WorldSpec generate_world(const GeneratorRef& ref);

}  // namespace kestrel::sim
