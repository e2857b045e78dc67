// The rubble of a collapsed building (issue 23): what is left of a storey's
// walls, floor slabs fallen at an angle onto heaps of debris (the voids under
// them are where a rescue team looks first), column stubs and loose chunks,
// all on rough ground. Nothing is axis-aligned and little is flat, so the
// odometry matches against clutter rather than planes.
#include <algorithm>
#include <cmath>

#include "generators.hpp"
#include "terrain.hpp"

namespace kestrel::sim::gen {

WorldSpec rubble(Rng& rng, const GeneratorParams& p) {
  WorldSpec w;
  w.name = "rubble";
  const double L = p.length, W = p.width, H = p.height;  // the building's footprint and storey height
  const double x_min = -10, x_max = L + 8, y_min = -6, y_max = W + 6;
  w.has_ground = false;  // the terrain mesh is the ground
  w.start = ground_pose(-6, W / 2, 0, 0);
  const Vec3 goal(L + 4, W / 2, 0);

  HeightField ground(x_min, y_min, x_max, y_max, 0.5);
  add_waves(&ground, rng, 0.15, 0.03);
  const int heaps = int(std::round(3 + 6 * p.density));
  for (int i = 0; i < heaps; ++i)
    add_mound(&ground, uni(rng, 1, L - 1), uni(rng, 1, W - 1), uni(rng, 1.5, 3.5), uni(rng, 0.5, 1.8));
  flatten(&ground, w.start.position.x(), w.start.position.y(), p.keep_free);
  flatten(&ground, goal.x(), goal.y(), p.keep_free);
  w.start.position.z() = ground.height(w.start.position.x(), w.start.position.y());
  w.poses["goal"] = ground_pose(goal.x(), goal.y(), ground.height(goal.x(), goal.y()) + 1.5, 0);
  const double z0 = ground.min_height();
  w.ground_z = z0;
  w.bounds = Box{Vec3(x_min, y_min, z0 - 0.5), Vec3(x_max, y_max, H + 4)};

  KeepOut keep;
  keep.add(w.start.position.x(), w.start.position.y(), p.keep_free + kPlannerClearance);
  keep.add(goal.x(), goal.y(), p.keep_free + kPlannerClearance);
  MeshBuilder debris;
  // The outer walls, broken into segments of which some still stand, to a
  // jagged height, out of plumb by up to 9 deg and knocked out of line.
  const Eigen::Vector2d corners[5] = {{0, 0}, {L, 0}, {L, W}, {0, W}, {0, 0}};
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector2d a = corners[side], b = corners[side + 1];
    const double len = (b - a).norm(), yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    for (double s = 0; s < len - 0.5;) {
      const double seg = std::min(uni(rng, 1.5, 3.0), len - s);
      const double height = uni(rng, 0.3, 1.0) * H, lean = uni(rng, -0.15, 0.15), skew = uni(rng, -0.08, 0.08);
      const bool stands = uni(rng, 0, 1) < 0.45 + 0.3 * p.density;
      const Eigen::Vector2d c = a + (s + seg / 2) / len * (b - a);
      s += seg;
      if (!stands || !keep.clear(c.x(), c.y(), seg / 2)) continue;
      const double base = ground.height(c.x(), c.y()) - 0.3;  // founded below the heaps
      debris.box(Vec3(c.x(), c.y(), base + height / 2), Vec3(seg / 2, 0.15, height / 2), rotation_rpy(lean, 0, yaw + skew));
    }
  }
  // Fallen slabs: one edge on the ground, tilted 10-40 deg, a void beneath the
  // raised edge. Some lie flat on debris blocks instead (a pancake collapse).
  const int slabs = int(std::round(2 + 5 * p.density));
  for (int i = 0, tries = 0; i < slabs && tries < 50 * slabs; ++tries) {
    const double len = uni(rng, 3, 7), wid = uni(rng, 2.5, 5), yaw = uni(rng, -M_PI, M_PI);
    const double x = uni(rng, 1, L - 1), y = uni(rng, 1, W - 1);
    if (!keep.clear(x, y, 0.5 * std::hypot(len, wid))) continue;
    const double g = ground.height(x, y);
    if (uni(rng, 0, 1) < 0.3) {
      const double lift = uni(rng, 0.8, 1.5);
      debris.box(Vec3(x, y, g + lift), Vec3(len / 2, wid / 2, 0.125), rotation_rpy(uni(rng, -0.05, 0.05), 0, yaw));
      for (int k = 0; k < 3; ++k) {
        const Vec3 under = Vec3(x, y, 0) + rotation_rpy(0, 0, yaw) * Vec3(uni(rng, -0.4, 0.4) * len, uni(rng, -0.4, 0.4) * wid, 0);
        const double gu = ground.height(under.x(), under.y()), hb = g + lift - gu;
        if (hb > 0.2) debris.box(Vec3(under.x(), under.y(), gu + hb / 2 - 0.1), Vec3(0.4, 0.4, hb / 2), rotation_rpy(0, 0, uni(rng, 0, M_PI)));
      }
    } else {
      const double tilt = uni(rng, 10, 40) * M_PI / 180;
      debris.box(Vec3(x, y, g + 0.5 * len * std::sin(tilt) + 0.05), Vec3(len / 2, wid / 2, 0.125),
                 rotation_rpy(0, -tilt, yaw));
    }
    keep.add(x, y, 0.3 * len);
    ++i;
  }
  // Column stubs, broken off and leaning.
  const int columns = int(std::round(2 + 4 * p.density));
  for (int i = 0, tries = 0; i < columns && tries < 50 * columns; ++tries) {
    const double x = uni(rng, 1, L - 1), y = uni(rng, 1, W - 1), r = uni(rng, 0.2, 0.3);
    if (!keep.clear(x, y, r + 1.0)) continue;
    const double h = uni(rng, 1.0, 0.6 * H), lean = uni(rng, 0, 0.25), dir = uni(rng, 0, 2 * M_PI);
    const Vec3 base(x, y, ground.height(x, y) - 0.2);
    debris.prism(base, base + h * Vec3(std::sin(lean) * std::cos(dir), std::sin(lean) * std::sin(dir), std::cos(lean)), r, r, 8);
    keep.add(x, y, r);
    ++i;
  }
  // Loose chunks, partly buried, at any angle.
  const int chunks = int(std::round(10 + 40 * p.density));
  for (int i = 0, tries = 0; i < chunks && tries < 50 * chunks; ++tries) {
    const double x = uni(rng, -1, L + 1), y = uni(rng, -1, W + 1);
    const Vec3 half(uni(rng, 0.1, 0.5), uni(rng, 0.1, 0.5), uni(rng, 0.1, 0.4));
    if (!keep.clear(x, y, half.norm())) continue;
    debris.box(Vec3(x, y, ground.height(x, y) + 0.3 * half.z()), half,
               rotation_rpy(uni(rng, -M_PI, M_PI), uni(rng, -M_PI / 2, M_PI / 2), uni(rng, -M_PI, M_PI)));
    ++i;
  }
  MeshBuilder terrain;
  ground.add_to(&terrain);
  w.meshes.push_back(terrain.take("rubble: ground", true));
  w.meshes.push_back(debris.take("rubble: debris"));
  return w;
}

}  // namespace kestrel::sim::gen
