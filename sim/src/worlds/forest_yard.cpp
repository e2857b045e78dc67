// A rough-terrain yard among trees (issue 23): undulating ground with rocks,
// and trees whose crowns are clouds of leaves. A beam finds a leaf or slips
// through the gaps, so a crown returns a sparse, scattered cloud that changes
// with every viewpoint: the opposite of the clean surfaces LiDAR odometry
// and the occupancy map are tuned on.
#include <algorithm>
#include <cmath>

#include "generators.hpp"
#include "terrain.hpp"

namespace kestrel::sim::gen {
namespace {

constexpr double kLeafSize = 0.12;       // m, a leaf's edge
constexpr double kLeavesPerM3 = 40.0;    // a crown's leaf density

/// Leaves uniformly in an ellipsoid of semi-axes r, each a small triangle
/// at a random orientation.
void add_foliage(MeshBuilder* mesh, Rng& rng, const Vec3& centre, const Vec3& r) {
  const int n = int(std::round(kLeavesPerM3 * 4.0 / 3.0 * M_PI * r.x() * r.y() * r.z()));
  for (int i = 0; i < n;) {
    const Vec3 u(uni(rng, -1, 1), uni(rng, -1, 1), uni(rng, -1, 1));
    if (u.squaredNorm() > 1) continue;
    const Mat3 R = rotation_rpy(uni(rng, -M_PI, M_PI), uni(rng, -M_PI / 2, M_PI / 2), uni(rng, -M_PI, M_PI));
    const Vec3 c = centre + u.cwiseProduct(r);
    const double s = kLeafSize / std::sqrt(3.0);  // an equilateral triangle of edge kLeafSize
    mesh->triangle(c + R * Vec3(s, 0, 0), c + R * Vec3(-0.5 * s, 0.866 * s, 0), c + R * Vec3(-0.5 * s, -0.866 * s, 0));
    ++i;
  }
}

}  // namespace

WorldSpec forest_yard(Rng& rng, const GeneratorParams& p) {
  WorldSpec w;
  w.name = "forest_yard";
  const double L = p.length, W = p.width, H = p.height;  // H: the tallest trees' scale
  const double x_min = -8, x_max = L + 8, y_min = -4, y_max = W + 4;
  w.has_ground = false;
  w.start = ground_pose(-4, W / 2, 0, 0);
  const Vec3 goal(L + 4, W / 2, 0);

  HeightField ground(x_min, y_min, x_max, y_max, 0.5);
  add_waves(&ground, rng, 0.3, 0.02);
  for (int i = 0; i < 3; ++i) add_mound(&ground, uni(rng, 0, L), uni(rng, 0, W), uni(rng, 3, 6), uni(rng, -0.8, 1.2));
  flatten(&ground, w.start.position.x(), w.start.position.y(), p.keep_free);
  flatten(&ground, goal.x(), goal.y(), p.keep_free);
  w.start.position.z() = ground.height(w.start.position.x(), w.start.position.y());
  w.poses["goal"] = ground_pose(goal.x(), goal.y(), ground.height(goal.x(), goal.y()) + 1.5, 0);
  w.ground_z = ground.min_height();
  w.bounds = Box{Vec3(x_min, y_min, w.ground_z - 0.5), Vec3(x_max, y_max, H + 4)};

  KeepOut keep;
  keep.add(w.start.position.x(), w.start.position.y(), p.keep_free);
  keep.add(goal.x(), goal.y(), p.keep_free);
  MeshBuilder trees, rocks;
  const int n_trees = int(std::round(p.density * L * W / 40.0));
  for (int i = 0, tries = 0; i < n_trees && tries < 50 * n_trees; ++tries) {
    const double x = uni(rng, 0, L), y = uni(rng, 0, W);
    const double crown = uni(rng, 1.2, 2.8), trunk_r = uni(rng, 0.12, 0.35), height = uni(rng, 4.0, H + 2.0);
    // Gaps of 1.6 m at least between crowns, as between pillar_forest's trunks.
    if (!keep.clear(x, y, crown + 1.6)) continue;
    const Vec3 base(x, y, ground.height(x, y) - 0.2);
    const Vec3 top = base + Vec3(uni(rng, -0.3, 0.3), uni(rng, -0.3, 0.3), height);
    trees.prism(base, top, trunk_r, 0.4 * trunk_r, 8);
    const Vec3 crown_r(crown, crown * uni(rng, 0.8, 1.2), uni(rng, 1.2, 2.2));
    const Vec3 crown_c = top - Vec3(0, 0, 0.6 * crown_r.z());
    add_foliage(&trees, rng, crown_c, crown_r);
    for (int k = 0; k < 4; ++k) {  // branches from the trunk out into the crown
      const double a = uni(rng, 0, 2 * M_PI), along = uni(rng, 0.4, 0.9);
      const Vec3 from = base + (crown_c - base) * along;
      trees.prism(from, crown_c + Vec3(0.8 * crown_r.x() * std::cos(a), 0.8 * crown_r.y() * std::sin(a), uni(rng, -0.3, 0.5)),
                  0.05, 0.02, 5);
    }
    keep.add(x, y, crown);
    ++i;
  }
  const int n_bushes = int(std::round(p.density * L * W / 60.0));
  for (int i = 0, tries = 0; i < n_bushes && tries < 50 * n_bushes; ++tries) {
    const double x = uni(rng, 0, L), y = uni(rng, 0, W), r = uni(rng, 0.6, 1.2);
    if (!keep.clear(x, y, r + 1.6)) continue;
    const double hz = uni(rng, 0.4, 0.8);
    add_foliage(&trees, rng, Vec3(x, y, ground.height(x, y) + hz), Vec3(r, r, hz));
    keep.add(x, y, r);
    ++i;
  }
  const int n_rocks = int(std::round(p.density * L * W / 25.0));
  for (int i = 0, tries = 0; i < n_rocks && tries < 50 * n_rocks; ++tries) {
    const double x = uni(rng, -2, L + 2), y = uni(rng, -2, W + 2);
    const Vec3 half(uni(rng, 0.2, 0.8), uni(rng, 0.2, 0.8), uni(rng, 0.15, 0.5));
    if (!keep.clear(x, y, half.norm() + 0.5)) continue;
    rocks.box(Vec3(x, y, ground.height(x, y) + 0.2 * half.z()), half,
              rotation_rpy(uni(rng, -0.5, 0.5), uni(rng, -0.5, 0.5), uni(rng, -M_PI, M_PI)));
    keep.add(x, y, half.norm());
    ++i;
  }
  MeshBuilder terrain;
  ground.add_to(&terrain);
  w.meshes.push_back(terrain.take("forest_yard: ground", true));
  w.meshes.push_back(trees.take("forest_yard: trees"));
  w.meshes.push_back(rocks.take("forest_yard: rocks"));
  return w;
}

}  // namespace kestrel::sim::gen
