// A long road tunnel (issue 23): a horseshoe section of smooth shotcrete,
// straight for `length` metres, entered from a yard through a portal. Inside,
// every scan is a tube: nothing in it tells one metre of the axis from the
// next, so LiDAR odometry is degenerate along it once the portal and the far
// wall are out of range. A few cabinets on the walls (more with `density`)
// are all the features it has.
#include <algorithm>
#include <cmath>
#include <vector>

#include "generators.hpp"
#include "kestrel/portable_random.hpp"
#include "mesh_builder.hpp"

namespace kestrel::sim::gen {
namespace {

constexpr double kRingStep = 2.0;       // m between the lining's rings
constexpr double kLiningRoughness = 0.0;  // m, 1-sigma, per ring vertex

/// The section as a polyline (y, z) from the left foot over the crown to the
/// right foot: vertical walls and an elliptical arch.
std::vector<Eigen::Vector2d> horseshoe(double width, double height) {
  const double a = std::min(width / 2, 0.45 * height), wall = height - a;
  std::vector<Eigen::Vector2d> s = {{-width / 2, 0.0}, {-width / 2, wall / 2}, {-width / 2, wall}};
  constexpr int kArch = 12;
  for (int i = 1; i < kArch; ++i) {
    const double t = M_PI - M_PI * i / kArch;
    s.emplace_back(width / 2 * std::cos(t), wall + a * std::sin(t));
  }
  s.insert(s.end(), {{width / 2, wall}, {width / 2, wall / 2}, {width / 2, 0.0}});
  return s;
}

}  // namespace

WorldSpec tunnel(Rng& rng, const GeneratorParams& p) {
  WorldSpec w;
  w.name = "tunnel";
  const double L = p.length, W = p.width, H = p.height;
  const double side = W / 2 + 8, hill = H + 6;  // the portal's face
  w.bounds = Box{Vec3(-16, -side, -0.5), Vec3(L + 1, side, hill)};
  w.flight_ceiling = H - kRoofClearance;
  w.start = ground_pose(-8, 0, 0, 0);
  w.poses["goal"] = ground_pose(L - 8, 0, 1.5, 0);

  const std::vector<Eigen::Vector2d> section = horseshoe(W, H);
  PortableNormal rough(0.0, kLiningRoughness);
  // The lining: rings every kRingStep, each vertex pushed along its outward
  // normal by the roughness; neighbouring rings joined by quads.
  const int rings = int(std::ceil(L / kRingStep)) + 1;
  std::vector<std::vector<Vec3>> ring(rings);
  for (int r = 0; r < rings; ++r) {
    const double x = std::min(r * kRingStep, L);
    for (const Eigen::Vector2d& q : section) {
      const Eigen::Vector2d out = q.y() > 0.01 && std::abs(q.x()) < W / 2 - 1e-9
                                      ? Eigen::Vector2d(q.x(), q.y() - (H - std::min(W / 2, 0.45 * H))).normalized()
                                      : Eigen::Vector2d(q.x() > 0 ? 1.0 : -1.0, 0.0);
      const double d = (r == 0 || r == rings - 1) ? 0.0 : rough(rng);  // the ends meet the portal and the far wall
      ring[r].emplace_back(x, q.x() + d * out.x(), std::max(0.0, q.y() + d * out.y()));
    }
  }
  MeshBuilder lining, fittings;
  for (int r = 0; r + 1 < rings; ++r)
    for (size_t i = 0; i + 1 < section.size(); ++i) lining.quad(ring[r][i], ring[r][i + 1], ring[r + 1][i + 1], ring[r + 1][i]);
  // The far wall, closing the section.
  const Vec3 centre(L, 0, H / 2);
  for (size_t i = 0; i + 1 < section.size(); ++i) lining.triangle(centre, ring.back()[i], ring.back()[i + 1]);
  lining.triangle(centre, ring.back().back(), ring.back().front());
  // The portal: the hillside's face around the mouth (beside the walls, and
  // from the arch up), and the hill's top.
  lining.quad(Vec3(0, -side, 0), Vec3(0, -W / 2, 0), Vec3(0, -W / 2, hill), Vec3(0, -side, hill));
  lining.quad(Vec3(0, W / 2, 0), Vec3(0, side, 0), Vec3(0, side, hill), Vec3(0, W / 2, hill));
  for (size_t i = 2; i + 3 < section.size(); ++i) {
    const Eigen::Vector2d a = section[i], b = section[i + 1];
    lining.quad(Vec3(0, a.x(), a.y()), Vec3(0, b.x(), b.y()), Vec3(0, b.x(), hill), Vec3(0, a.x(), hill));
  }
  lining.quad(Vec3(0, -side, hill), Vec3(0, side, hill), Vec3(L, side, hill), Vec3(L, -side, hill));

  // Cabinets on the walls, clear of the first and last 10 m.
  const int cabinets = int(std::round(p.density * L / 10.0));
  for (int i = 0; i < cabinets; ++i) {
    const double x = uni(rng, 10, std::max(10.0, L - 10)), s = uni(rng, 0, 1) < 0.5 ? -1.0 : 1.0;
    const Vec3 half(uni(rng, 0.3, 0.8), 0.25, uni(rng, 0.6, 1.0));
    fittings.box(Vec3(x, s * (W / 2 - half.y()), half.z()), half, Mat3::Identity());
  }
  // A broken-down truck before the far wall, and the yard in front of the
  // portal: containers and vans along its sides.
  fittings.box(Vec3(L - 3, (uni(rng, 0, 1) < 0.5 ? -1 : 1) * (W / 2 - 1.4), 1.4), Vec3(2.5, 1.2, 1.4), Mat3::Identity());
  KeepOut keep;
  for (double x = -16; x <= 0; x += 0.5) keep.add(x, 0, p.keep_free + kPlannerClearance);
  for (int i = 0, tries = 0; i < 4 && tries < 200; ++tries) {
    const Vec3 half = uni(rng, 0, 1) < 0.5 ? Vec3(3.03, 1.22, 1.3) : Vec3(2.5, 1.0, uni(rng, 1.0, 1.3));
    const double x = uni(rng, -15 + half.x(), -1 - half.x()), y = (uni(rng, 0, 1) < 0.5 ? -1 : 1) * uni(rng, 3, side - 2);
    const double yaw = uni(rng, -0.3, 0.3);
    if (!keep.clear(x, y, half.head<2>().norm())) continue;
    fittings.box(Vec3(x, y, half.z()), half, rotation_rpy(0, 0, yaw));
    keep.add(x, y, half.head<2>().norm());
    ++i;
  }
  w.meshes.push_back(lining.take("tunnel: lining"));
  w.meshes.push_back(fittings.take("tunnel: fittings"));
  return w;
}

}  // namespace kestrel::sim::gen
