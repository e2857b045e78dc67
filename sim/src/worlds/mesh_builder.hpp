#pragma once
// Procedural triangle meshes for the generated worlds (internal to
// libkestrel_sim): solids as closed surfaces, terrain as a height field.
// Winding is not relied on: the ray caster takes |cos| of the normal and the
// distance query the closest point, so any orientation is right.
#include <string>

#include "kestrel/sim/world_spec.hpp"

namespace kestrel::sim::gen {

class MeshBuilder {
 public:
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c);
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
  /// A closed box of half extents `half`, turned by R about its centre.
  void box(const Vec3& center, const Vec3& half, const Mat3& R);
  /// A closed, possibly tapered and leaning, n-sided prism from `base`
  /// (radius r0) to `top` (radius r1): tree trunks, column stubs.
  void prism(const Vec3& base, const Vec3& top, double r0, double r1, int sides);

  size_t triangle_count() const { return mesh_.triangles.size(); }
  /// The mesh built so far, named `name` in messages; the builder is empty after.
  MeshSpec take(const std::string& name, bool ground = false);

 private:
  int vertex(const Vec3& p);
  MeshSpec mesh_;
};

/// A rotation from roll, pitch, yaw (R = Rz Ry Rx).
Mat3 rotation_rpy(double roll, double pitch, double yaw);

}  // namespace kestrel::sim::gen
