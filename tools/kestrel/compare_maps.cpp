#include "compare_maps.hpp"

#include "kestrel/obstacle_grid.hpp"

#include <cmath>
#include <functional>
#include <random>

#include "kestrel/sim/world.hpp"
#include "kestrel/sim/world_generator.hpp"
#include "kestrel/portable_random.hpp"

namespace kestrel::cli {
namespace {

// The ICRA 2021 protocol's outdoor map: buildings of random footprint and
// height on open ground, the centre kept free for the start.
sim::WorldSpec city(const Vec3& size, double density, uint64_t seed) {
  sim::WorldSpec w;
  w.name = "city";
  w.bounds = Box{Vec3(0, 0, -0.5), Vec3(size.x(), size.y(), size.z())};
  w.start.position = Vec3(size.x() / 2, size.y() / 2, 0);
  std::mt19937_64 rng(seed);  // portable draws: the same city with any standard library
  auto u = [](std::mt19937_64& g) { return portable_uniform(g, 0.0, 1.0); };
  const double target_area = density * size.x() * size.y();
  double area = 0;
  for (int tries = 0; area < target_area && tries < 10000; ++tries) {
    sim::BoxSpec b;
    b.size = Vec3(6 + 14 * u(rng), 6 + 14 * u(rng), 3 + (size.z() - 2) * u(rng));
    b.center = Vec3(u(rng) * size.x(), u(rng) * size.y(), b.size.z() / 2);
    b.yaw = u(rng) < 0.3 ? (u(rng) - 0.5) : 0.0;
    const Vec3 c(size.x() / 2, size.y() / 2, 0);
    if ((b.center.head<2>() - c.head<2>()).norm() < 0.5 * b.size.head<2>().norm() + 6.0) continue;
    w.boxes.push_back(b);
    area += b.size.x() * b.size.y();
  }
  return w;
}

// Occupied voxel centres: cells far from all geometry are skipped whole.
std::vector<Vec3f> rasterise(const sim::World& world, const Box& box, double res) {
  std::vector<Vec3f> out;
  const double half_diag = std::sqrt(3.0) / 2.0;
  std::function<void(const Vec3&, double)> visit = [&](const Vec3& lo, double s) {
    const Vec3 c = lo + Vec3::Constant(s / 2);
    const double d = world.distance(c, 0.0);
    if (d > s * half_diag + 1e-9) return;
    if (s <= res * 1.0001) {
      out.emplace_back(c.cast<float>());
      return;
    }
    const double h = s / 2;
    for (int i = 0; i < 8; ++i) visit(lo + Vec3((i & 1) * h, ((i >> 1) & 1) * h, ((i >> 2) & 1) * h), h);
  };
  const double root = res * 32;  // 8 m cells at 25 cm
  for (double x = box.min.x(); x < box.max.x(); x += root)
    for (double y = box.min.y(); y < box.max.y(); y += root)
      for (double z = box.min.z(); z < box.max.z(); z += root) visit(Vec3(x, y, z), root);
  return out;
}

}  // namespace

ProblemMap build_problem_map(const Params& p, uint64_t seed) {
  sim::WorldSpec spec;
  const std::string gen = p.get_string("generator");
  const auto& sz = p.get_vector("size");
  const Vec3 size(sz[0], sz[1], sz[2]);
  if (!p.get_string("world").empty()) {
    spec = sim::World::load(p.get_string("world"))->spec();
  } else if (gen == "city") {
    spec = city(size, p.get_double("density"), seed);
  } else {
    sim::GeneratorParams g;
    g.length = size.x();
    g.width = size.y();
    g.height = size.z();
    g.density = p.get_double("density");
    spec = sim::generate_world(sim::world_kind(gen), seed, g);
  }
  spec.actors.clear();  // planning problems are static
  const sim::World world(spec);
  ProblemMap m;
  m.resolution = p.get_double("resolution");
  m.bounds = spec.bounds;
  m.map = make_grid_obstacle_map(rasterise(world, spec.bounds, m.resolution), m.resolution, 0.0);
  m.description = spec.name + ": " + std::to_string(m.map->centres().size()) + " occupied voxels";
  return m;
}

}  // namespace kestrel::cli
