// Random worlds for campaigns. Clutter is placed by rejection sampling so that
// it keeps clear of the start, the goal and the openings between them; the
// draws come in a fixed order so a seed always gives the same world.
#include "kestrel/sim/world_generator.hpp"

#include "worlds/generators.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace kestrel::sim::gen {
namespace {

void add_closed_walls(WorldSpec* w, double x0, double y0, double x1, double y1, double h, double t) {
  w->walls.push_back({{x0, y0}, {x1, y0}, 0.0, h, t, {}});
  w->walls.push_back({{x1, y0}, {x1, y1}, 0.0, h, t, {}});
  w->walls.push_back({{x1, y1}, {x0, y1}, 0.0, h, t, {}});
}

/// The yard in front of the hall: containers, parked vans and pallet stacks on
/// both sides of the approach to the gate. Without them the take-off sees only
/// the ground and the hall's front wall, and LiDAR odometry cannot tell where
/// along the wall it is (MARS reports the translation along y as degenerate
/// for the whole take-off, and wind then carries the estimate away). A real
/// yard has such things; indoor_gate's has too.
void add_yard(Rng& rng, WorldSpec* w, const GeneratorParams& p, double x_min) {
  const double cy = p.width / 2;
  const double y_reach = cy + 4.5;  // the site's bounds, from the approach's centre line
  KeepOut keep;  // the start and the corridor to the gate, planner clearance wide
  for (double x = w->start.position.x(); x <= 0.0; x += 0.5) keep.add(x, cy, p.keep_free + kPlannerClearance);
  keep.add(0, cy, p.gate_width / 2 + p.keep_free);
  for (const double side : {-1.0, 1.0}) {  // each side of the approach gets some
    const int n = 3 + int(uni(rng, 0, 2));
    for (int i = 0, tries = 0; i < n && tries < 100; ++tries) {
      const int kind = int(uni(rng, 0, 3));
      const Vec3 size = kind == 0 ? Vec3(6.06, 2.44, 2.59)                                     // 20 ft container
                  : kind == 1 ? Vec3(5.0, 2.0, uni(rng, 2.0, 2.6))                       // van
                              : Vec3(1.2, 1.0, 0.15 * std::round(uni(rng, 4, 12)));     // pallet stack
      const double yaw = kind == 0 ? (uni(rng, 0, 1) < 0.5 ? 0.0 : M_PI / 2) : uni(rng, -M_PI / 2, M_PI / 2);
      const double r = 0.5 * std::hypot(size.x(), size.y());
      if (y_reach - r < 3.0 || x_min + r > -0.5 - r) continue;  // does not fit this site
      const double x = uni(rng, x_min + r, -0.5 - r), y = cy + side * uni(rng, 3.0, y_reach - r);
      if (!keep.clear(x, y, r)) continue;
      w->boxes.push_back({Vec3(x, y, size.z() / 2), size, yaw});
      keep.add(x, y, r);
      ++i;
    }
  }
}

}  // namespace

WorldSpec cluttered_hall(Rng& rng, const GeneratorParams& p) {
  WorldSpec w;
  w.name = "cluttered_hall";
  const double L = p.length, W = p.width, H = p.height, t = 0.3;
  w.bounds = Box{Vec3(-12, -5, -0.5), Vec3(L + 5, W + 5, H + 3)};
  add_closed_walls(&w, 0, 0, L, W, H, t);
  const double gate_top = std::min(4.5, H - 0.5);
  WallSpec front{{0, W}, {0, 0}, 0.0, H, t, {{W / 2, p.gate_width, 0.0, gate_top}}};
  w.walls.push_back(front);
  w.boxes.push_back({Vec3(L / 2, W / 2, H + 0.1), Vec3(L + t, W + t, 0.2), 0.0});  // roof
  w.flight_ceiling = H - kRoofClearance;
  w.start = ground_pose(-6, W / 2, 0, 0);
  w.poses["goal"] = ground_pose(L - 3, W / 2, 1.5, 0);
  KeepOut keep;
  keep.add(0, W / 2, p.gate_width / 2 + p.keep_free);
  keep.add(L - 3, W / 2, p.keep_free);
  const int n = int(std::round(p.density * L * W / 10.0));
  for (int i = 0, tries = 0; i < n && tries < 50 * n; ++tries) {
    const int kind = int(uni(rng, 0, 3));
    const double x = uni(rng, 1.5, L - 1.5), y = uni(rng, 1.5, W - 1.5);
    if (kind == 0) {  // shelf rack along x or y
      const double len = uni(rng, 2, 6), depth = uni(rng, 0.5, 1.0), hh = uni(rng, 2, std::min(5.0, H - 1));
      const double yaw = kind == 0 ? (uni(rng, 0, 1) < 0.5 ? 0.0 : M_PI / 2) : uni(rng, -M_PI / 2, M_PI / 2);
      if (!keep.clear(x, y, 0.5 * len + 0.8)) continue;
      w.boxes.push_back({Vec3(x, y, hh / 2), Vec3(len, depth, hh), yaw});
      keep.add(x, y, 0.5 * len);
    } else if (kind == 1) {  // pillar to the roof
      const double r = uni(rng, 0.2, 0.4);
      if (!keep.clear(x, y, r + 1.2)) continue;
      w.cylinders.push_back({Vec3(x, y, 0), r, H});
      keep.add(x, y, r);
    } else {  // crate stack
      const double s = uni(rng, 0.6, 1.6), hh = uni(rng, 0.5, 2.5);
      if (!keep.clear(x, y, 0.75 * s + 1.2)) continue;
      w.boxes.push_back({Vec3(x, y, hh / 2), Vec3(s, s, hh), uni(rng, -M_PI, M_PI)});
      keep.add(x, y, 0.75 * s);
    }
    ++i;
  }
  add_yard(rng, &w, p, w.bounds.min.x() + 0.5);  // drawn last: the hall's inside is as before for a seed
  return w;
}

WorldSpec pillar_forest(Rng& rng, const GeneratorParams& p) {
  WorldSpec w;
  w.name = "pillar_forest";
  const double L = p.length, W = p.width;
  w.bounds = Box{Vec3(-8, -3, -0.5), Vec3(L + 8, W + 3, p.height + 4)};
  w.start = ground_pose(-4, W / 2, 0, 0);
  w.poses["goal"] = ground_pose(L + 4, W / 2, 1.5, 0);
  KeepOut keep;
  const int n = int(std::round(p.density * L * W / 5.0));
  for (int i = 0, tries = 0; i < n && tries < 50 * n; ++tries) {
    const double x = uni(rng, 0, L), y = uni(rng, 0, W), r = uni(rng, 0.15, 0.6), h = uni(rng, 3, p.height + 3);
    // Gaps of at least 1.6 m between trunks: the 0.5 m body plus margin fits.
    if (!keep.clear(x, y, r + 1.6)) continue;
    w.cylinders.push_back({Vec3(x, y, 0), r, h});
    keep.add(x, y, r);
    ++i;
  }
  return w;
}

WorldSpec rooms(Rng& rng, const GeneratorParams& p) {
  WorldSpec w;
  w.name = "rooms";
  const double L = p.length, W = p.width, H = std::min(p.height, 4.0), t = 0.2;
  const int nx = std::max(1, int(L / 6.0)), ny = std::max(1, int(W / 6.0));
  const double rx = L / nx, ry = W / ny;
  if (rx < p.door_width + 1.0 || ry < p.door_width + 1.0) throw std::invalid_argument("generate_world: rooms too small for doors");
  w.bounds = Box{Vec3(-2, -2, -0.5), Vec3(L + 2, W + 2, H + 2)};
  add_closed_walls(&w, 0, 0, L, W, H, t);
  w.walls.push_back({{0, W}, {0, 0}, 0.0, H, t, {}});
  w.boxes.push_back({Vec3(L / 2, W / 2, H + 0.1), Vec3(L + t, W + t, 0.2), 0.0});  // ceiling
  w.flight_ceiling = H - kRoofClearance;
  const double door_top = std::min(3.0, H - 0.5);  // d_min above the floor and below the lintel
  auto door_at = [&](double len) { return uni(rng, p.door_width / 2 + 0.4, len - p.door_width / 2 - 0.4); };
  // Every wall between neighbouring rooms has one door: all rooms connect.
  // Furniture keeps clear of the doors by the planner's safety distance.
  KeepOut doors;
  const double door_keep = p.door_width / 2 + kPlannerClearance;
  for (int i = 1; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double at = door_at(ry);
      w.walls.push_back({{i * rx, j * ry}, {i * rx, (j + 1) * ry}, 0.0, H, t, {{at, p.door_width, 0.0, door_top}}});
      doors.add(i * rx, j * ry + at, door_keep);
    }
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double at = door_at(rx);
      w.walls.push_back({{i * rx, j * ry}, {(i + 1) * rx, j * ry}, 0.0, H, t, {{at, p.door_width, 0.0, door_top}}});
      doors.add(i * rx + at, j * ry, door_keep);
    }
  w.start = ground_pose(rx / 2, ry / 2, 0, 0);
  w.poses["goal"] = ground_pose(L - rx / 2, W - ry / 2, 1.2, 0);
  // Furniture along the walls, clear of the room centres (start and goal).
  const int n = int(std::round(p.density * nx * ny * 3));
  for (int k = 0, tries = 0; k < n && tries < 50 * n; ++tries) {
    const int i = int(uni(rng, 0, nx)), j = int(uni(rng, 0, ny));
    const double sx = uni(rng, 0.4, 1.2), sy = uni(rng, 0.4, 1.2), sz = uni(rng, 0.5, 2.0);
    const int side = int(uni(rng, 0, 4));
    double x = i * rx + rx / 2, y = j * ry + ry / 2;
    if (side == 0) x = i * rx + t / 2 + sx / 2 + 0.05;
    if (side == 1) x = (i + 1) * rx - t / 2 - sx / 2 - 0.05;
    if (side == 2) y = j * ry + t / 2 + sy / 2 + 0.05;
    if (side == 3) y = (j + 1) * ry - t / 2 - sy / 2 - 0.05;
    if (side < 2) y += uni(rng, -0.3, 0.3) * ry;
    else x += uni(rng, -0.3, 0.3) * rx;
    if (!doors.clear(x, y, 0.5 * std::hypot(sx, sy))) continue;  // in front of a door: drawn again
    w.boxes.push_back({Vec3(x, y, sz / 2), Vec3(sx, sy, sz), 0.0});
    ++k;
  }
  return w;
}

}  // namespace kestrel::sim::gen

namespace kestrel::sim {

const std::vector<std::string>& world_kind_names() {
  // In WorldKind's order.
  static const std::vector<std::string> names = {"cluttered_hall", "pillar_forest", "rooms", "rubble",
                                                 "forest_yard",    "tunnel",        "smoke_hall"};
  return names;
}

WorldKind world_kind(const std::string& name) {
  const auto& names = world_kind_names();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return WorldKind(i);
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown world kind '" + name + "' (one of " + all + ")");
}

const std::string& name_of(WorldKind kind) { return world_kind_names().at(size_t(kind)); }

WorldSpec generate_world(WorldKind kind, uint64_t seed, const GeneratorParams& p) {
  if (!(p.length > 0 && p.width > 0 && p.height > 0)) throw std::invalid_argument("generate_world: sizes must be > 0");
  // The worlds are built in memory, their terrain and clutter by the square
  // metre: a size of 1e45 (found by fuzzing world files) overflowed the
  // terrain's grid size (undefined behaviour) long before memory ran out.
  constexpr double kMaxSide = 500, kMaxHeight = 100;
  if (!(p.length <= kMaxSide && p.width <= kMaxSide && p.height <= kMaxHeight))
    throw std::invalid_argument("generate_world: sizes must be at most 500 m long and wide, 100 m high");
  if (!(p.density >= 0 && p.density <= 1)) throw std::invalid_argument("generate_world: density must be in [0, 1]");
  if (!(p.door_width > 0 && p.gate_width > 0 && p.keep_free >= 0))
    throw std::invalid_argument("generate_world: door_width, gate_width must be > 0 and keep_free >= 0");
  gen::Rng rng(seed);
  WorldSpec w;
  switch (kind) {
    case WorldKind::ClutteredHall: w = gen::cluttered_hall(rng, p); break;
    case WorldKind::PillarForest: w = gen::pillar_forest(rng, p); break;
    case WorldKind::Rooms: w = gen::rooms(rng, p); break;
    case WorldKind::Rubble: w = gen::rubble(rng, p); break;
    case WorldKind::ForestYard: w = gen::forest_yard(rng, p); break;
    case WorldKind::Tunnel: w = gen::tunnel(rng, p); break;
    case WorldKind::SmokeHall: w = gen::smoke_hall(rng, p); break;
    default: throw std::invalid_argument("generate_world: unknown world kind");
  }
  // A reference makes the world again only where the other parameters are
  // the defaults it assumes.
  const GeneratorParams d;
  if (p.door_width == d.door_width && p.gate_width == d.gate_width && p.keep_free == d.keep_free)
    w.generated = GeneratorRef{name_of(kind), seed, Vec3(p.length, p.width, p.height), p.density};
  return w;
}

WorldSpec generate_world(const GeneratorRef& ref) {
  GeneratorParams p;
  p.length = ref.size.x();
  p.width = ref.size.y();
  p.height = ref.size.z();
  p.density = ref.density;
  return generate_world(world_kind(ref.kind), ref.seed, p);
}

}  // namespace kestrel::sim
