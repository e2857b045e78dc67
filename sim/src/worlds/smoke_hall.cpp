// The paper's indoor scenario under the seed's own conditions (issue 23): a
// cluttered hall, built as meshes, after a fire. Hot smoke fills it from the
// roof down, a plume rises over the seat of the fire, a thin haze lies below
// and smoke drifts out of the gate. The odometry sees through it at
// shrinking range, and the map must not take the smoke's early returns for
// walls.
#include <cmath>

#include "generators.hpp"
#include "mesh_builder.hpp"

namespace kestrel::sim::gen {
namespace {

constexpr int kPillarSides = 16;

/// The hall's solids as one mesh: boxes and wall pieces as boxes, cylinders
/// as prisms.
MeshSpec as_mesh(const WorldSpec& w) {
  MeshBuilder m;
  std::vector<BoxSpec> boxes = w.boxes;
  for (const WallSpec& wall : w.walls) {
    const auto pieces = wall_boxes(wall);
    boxes.insert(boxes.end(), pieces.begin(), pieces.end());
  }
  for (const BoxSpec& b : boxes) m.box(b.center, 0.5 * b.size, rotation_rpy(0, 0, b.yaw));
  for (const CylinderSpec& c : w.cylinders)
    m.prism(c.base, c.base + Vec3(0, 0, c.height), c.radius, c.radius, kPillarSides);
  return m.take(w.name + ": structure");
}

SmokeSpec smoke(const Vec3& lo, const Vec3& hi, double return_rate) {
  SmokeSpec s;
  s.region = Box{lo, hi};
  s.return_rate = return_rate;
  s.extinction = 0.5 * return_rate;  // as configs/worlds/indoor_gate_smoke.yaml
  return s;
}

}  // namespace

WorldSpec smoke_hall(Rng& rng, const GeneratorParams& p) {
  WorldSpec w = cluttered_hall(rng, p);
  w.name = "smoke_hall";
  w.meshes.push_back(as_mesh(w));
  w.boxes.clear();
  w.walls.clear();
  w.cylinders.clear();
  const double L = p.length, W = p.width, H = p.height;
  // The hot layer under the roof, its floor at half to two thirds of the height.
  const double layer = H * uni(rng, 0.5, 0.65);
  const double dense = 0.15 + 0.25 * p.density;
  w.smoke.push_back(smoke(Vec3(0, 0, layer), Vec3(L, W, H), dense));
  w.smoke.push_back(smoke(Vec3(0, 0, 0), Vec3(L, W, layer), 0.1 * dense));
  // The plume over the fire: widening as it rises, densest at its core.
  const double fx = uni(rng, 0.3 * L, 0.8 * L), fy = uni(rng, 0.2 * W, 0.8 * W);
  for (int k = 0; k < 3; ++k) {
    const double r = 0.8 + 0.6 * k, z0 = k * layer / 3;
    w.smoke.push_back(smoke(Vec3(fx - r, fy - r, z0), Vec3(fx + r, fy + r, layer), 0.6 * dense));
  }
  // Smoke rolling out under the gate's lintel.
  w.smoke.push_back(smoke(Vec3(-4, W / 2 - p.gate_width / 2, std::min(3.0, layer)), Vec3(0, W / 2 + p.gate_width / 2, std::min(4.5, H - 0.5)),
                          0.5 * dense));
  return w;
}

}  // namespace kestrel::sim::gen
