#pragma once
// World YAML (configs/worlds/*.yaml) and triangle meshes (PLY/OBJ/STL).
//
// Format (all keys but `name` optional; units SI, angles in radians):
//   name: indoor_gate
//   ground: {z: 0.0}                  # or `ground: none`
//   bounds: {min: [x, y, z], max: [x, y, z]}
//   start: {position: [x, y, z], yaw: 0.0}
//   poses: {observation: {position: [x, y, z], yaw: 1.57}}
//   objects:
//     - box: {center: [x, y, z], size: [sx, sy, sz], yaw: 0}
//     - cylinder: {base: [x, y, z], radius: r, height: h}
//     - wall: {from: [x, y], to: [x, y], base: 0, height: 8, thickness: 0.3,
//              openings: [{offset: 10, width: 4, bottom: 0, top: 4.5}]}
//     - mesh: {file: rel/path.ply, position: [x, y, z], yaw: 0, scale: 1}
//   actors:
//     - {name: person, radius: 0.3, height: 1.8,
//        waypoints: [{t: 0, position: [x, y, z]}, {t: 5, position: [x, y, z]}]}
// or a generated world by reference (world_generator.hpp), nothing else but `name`:
//   generate: {kind: rubble, seed: 3, size: [30, 20, 8], density: 0.5}
#include <stdexcept>
#include <string>

#include "kestrel/sim/world_spec.hpp"

namespace kestrel::sim {

/// A malformed world file; the message names the file and the line.
struct WorldFileError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Parses a world YAML file. Mesh files are resolved relative to it.
/// Throws WorldFileError ("<file>:<line>: <what is wrong>").
WorldSpec load_world_spec(const std::string& path);

/// Parses world YAML text; `source_name` is used in messages and `base_dir`
/// to resolve mesh files.
WorldSpec parse_world_spec(const std::string& yaml_text, const std::string& source_name,
                           const std::string& base_dir);

/// Writes a spec as world YAML. A world with meshes is written only if it was
/// generated (WorldSpec::generated), as its `generate:` reference.
std::string to_yaml(const WorldSpec& spec);

/// Loads a triangle mesh from .ply, .obj or .stl; throws std::invalid_argument
/// naming the file when it cannot be read or holds no triangles.
MeshSpec load_mesh(const std::string& path);

}  // namespace kestrel::sim
