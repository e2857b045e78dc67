#include "mesh_builder.hpp"

#include <cmath>
#include <stdexcept>

namespace kestrel::sim::gen {

int MeshBuilder::vertex(const Vec3& p) {
  if (!p.allFinite()) throw std::invalid_argument("MeshBuilder: vertex is not finite");
  mesh_.vertices.push_back(p);
  return int(mesh_.vertices.size() - 1);
}

void MeshBuilder::triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const int i = vertex(a), j = vertex(b), k = vertex(c);
  mesh_.triangles.emplace_back(i, j, k);
}

void MeshBuilder::quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const int i = vertex(a), j = vertex(b), k = vertex(c), l = vertex(d);
  mesh_.triangles.emplace_back(i, j, k);
  mesh_.triangles.emplace_back(i, k, l);
}

void MeshBuilder::box(const Vec3& center, const Vec3& half, const Mat3& R) {
  if (!(half.array() > 0).all()) throw std::invalid_argument("MeshBuilder::box: half extents must be > 0");
  Vec3 c[8];
  for (int k = 0; k < 8; ++k)
    c[k] = center + R * Vec3((k & 1 ? 1 : -1) * half.x(), (k & 2 ? 1 : -1) * half.y(), (k & 4 ? 1 : -1) * half.z());
  // Corner k has bits (x, y, z); one quad per face.
  static const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) quad(c[f[0]], c[f[1]], c[f[2]], c[f[3]]);
}

void MeshBuilder::prism(const Vec3& base, const Vec3& top, double r0, double r1, int sides) {
  if (sides < 3 || !(r0 > 0) || !(r1 > 0)) throw std::invalid_argument("MeshBuilder::prism: need >= 3 sides and radii > 0");
  const Vec3 axis = top - base;
  if (!(axis.norm() > 1e-6)) throw std::invalid_argument("MeshBuilder::prism: base and top coincide");
  const Vec3 a = axis.normalized();
  const Vec3 u = (std::abs(a.z()) < 0.9 ? a.cross(Vec3::UnitZ()) : a.cross(Vec3::UnitX())).normalized();
  const Vec3 v = a.cross(u);
  for (int i = 0; i < sides; ++i) {
    const double t0 = 2 * M_PI * i / sides, t1 = 2 * M_PI * (i + 1) / sides;
    const Vec3 d0 = std::cos(t0) * u + std::sin(t0) * v, d1 = std::cos(t1) * u + std::sin(t1) * v;
    quad(base + r0 * d0, base + r0 * d1, top + r1 * d1, top + r1 * d0);
    triangle(base, base + r0 * d1, base + r0 * d0);
    triangle(top, top + r1 * d0, top + r1 * d1);
  }
}

MeshSpec MeshBuilder::take(const std::string& name, bool ground) {
  MeshSpec m = std::move(mesh_);
  mesh_ = MeshSpec{};
  m.file = name;
  m.ground = ground;
  return m;
}

Mat3 rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

}  // namespace kestrel::sim::gen
