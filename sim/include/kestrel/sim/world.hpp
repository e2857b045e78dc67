#pragma once
#include <limits>
// A ray-castable world: the static geometry in one Embree scene (boxes, walls,
// ground and meshes as triangles; cylinders as exact user geometry), actors
// tested analytically at each ray's own time so that a moving person needs no
// scene rebuild. All queries are const and safe to call from several threads.
#include <memory>
#include <optional>
#include <string>

#include "kestrel/sim/world_spec.hpp"

namespace kestrel::sim {

/// What a ray hit.
enum class HitKind { Ground, Static, Actor };

struct RayHit {
  double range = 0.0;          ///< distance from the origin along the unit direction
  Vec3 normal = Vec3::UnitZ();  ///< unit surface normal, facing the ray
  HitKind kind = HitKind::Static;
};

/// Which geometry a distance query considers.
/// NotGround leaves out the ground plane and the terrain meshes (what the
/// vehicle rests on); Terrain is the terrain meshes alone (+inf without).
enum class DistanceTo { Everything, NotGround, Terrain };

class World {
 public:
  /// Builds the scene. Throws std::invalid_argument naming the bad element
  /// (non-positive size, degenerate wall, mesh index out of range...).
  explicit World(WorldSpec spec);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Loads configs/worlds/*.yaml (see world_io.hpp) and builds it.
  static std::shared_ptr<const World> load(const std::string& yaml_path);

  const WorldSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  const Box& bounds() const { return spec_.bounds; }
  const Pose& start() const { return spec_.start; }
  double ground_z() const { return spec_.ground_z; }
  size_t triangle_count() const;

  /// Nearest hit of the ray origin + s * dir, s in (min_range, max_range],
  /// against static geometry and the actors where they are at time t.
  /// Precondition: dir is a unit vector (checked).
  std::optional<RayHit> raycast(const Vec3& origin, const Vec3& dir, double max_range, double t,
                                double min_range = 0.0) const;

  /// Ray casting of many rays that share one origin and one time (a LiDAR
  /// column): dirs are unit vectors, n of them; ranges[i] is set to the hit
  /// range or +infinity; cos_incidence[i] (optional, may be null) to
  /// |cos| of the angle between ray and surface normal. Uses Embree packets.
  void raycast_fan(const Vec3& origin, const Vec3f* dirs, int n, float min_range, float max_range,
                   double t, float* ranges, float* cos_incidence) const;

  /// Euclidean distance from p to the nearest geometry at time t (negative
  /// inside a solid is not reported: 0 inside). Searched within `within`
  /// only: a point farther from everything gets `within` (a bounded query
  /// is much cheaper among meshes).
  double distance(const Vec3& p, double t, DistanceTo what = DistanceTo::Everything,
                  double within = std::numeric_limits<double>::infinity()) const;

  /// The height of the ground under (x, y): the terrain meshes' top surface
  /// there, or the ground plane (ground_z() where there is neither).
  double ground_height(double x, double y) const;

  /// Foot centres of the actors at time t, in spec order.
  std::vector<Vec3> actor_positions(double t) const;

 private:
  /// Distance to the meshes `what` selects, searched within `within`.
  double mesh_distance(const Vec3& p, DistanceTo what, double within) const;
  struct Impl;
  WorldSpec spec_;
  std::unique_ptr<Impl> impl_;
};

using WorldPtr = std::shared_ptr<const World>;

}  // namespace kestrel::sim
