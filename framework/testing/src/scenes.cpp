#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace kestrel::testing::scenes {

namespace {

struct Aabb {
  Vec3 lo, hi;
};

// Slab test: entry distance of a ray from outside a box, +inf when it misses.
double ray_enter(const Vec3& o, const Vec3& d, const Aabb& b) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (o[i] < b.lo[i] || o[i] > b.hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[i] - o[i]) / d[i], c = (b.hi[i] - o[i]) / d[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 && t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

// Exit distance of a ray from inside a box (the room's walls, floor and ceiling).
double ray_exit(const Vec3& o, const Vec3& d, const Aabb& b) {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 1e-12) t = std::min(t, (b.hi[i] - o[i]) / d[i]);
    if (d[i] < -1e-12) t = std::min(t, (b.lo[i] - o[i]) / d[i]);
  }
  return t;
}

class VoxelShells {
 public:
  void box(const Vec3& lo, const Vec3& hi, const Box* hole = nullptr) {
    const Eigen::Vector3i a = cell(lo), b = cell(hi);
    for (int x = a.x(); x <= b.x(); ++x)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int z = a.z(); z <= b.z(); ++z) {
          if (!(x == a.x() || x == b.x() || y == a.y() || y == b.y() || z == a.z() || z == b.z())) continue;
          const Vec3 c = (Eigen::Vector3d(x, y, z).array() + 0.5) * kRes;
          if (hole && hole->contains(c)) continue;
          centres_.push_back(c.cast<float>());
        }
  }
  ObstacleMapPtr map() const { return make_kdtree_obstacle_map(centres_, kRes, 0.0); }

 private:
  static constexpr double kRes = 0.25;
  static Eigen::Vector3i cell(const Vec3& p) { return (p / kRes).array().floor().cast<int>(); }
  std::vector<Vec3f> centres_;
};

}  // namespace

Scan room_scan(const Iso3& sensor, double stamp, uint64_t seq) {
  const Aabb room{Vec3(-7, -5, -1.5), Vec3(7, 5, 2.5)};
  const std::vector<Aabb> solids{{Vec3(2.0, 1.0, -1.5), Vec3(2.6, 1.6, 2.5)},
                                 {Vec3(-3.0, -2.5, -1.5), Vec3(-2.2, -1.9, 2.5)},
                                 {Vec3(-1.0, 2.5, -1.5), Vec3(0.5, 3.5, -0.4)}};
  constexpr int kRings = 32, kColumns = 720;
  constexpr double kFov = 25.0 * M_PI / 180.0;
  Scan s;
  s.seq = seq;
  s.stamp = stamp;
  s.period = 0.1;
  s.points.reserve(kRings * kColumns);
  const Vec3 o = sensor.translation();
  for (int c = 0; c < kColumns; ++c) {
    const double az = 2.0 * M_PI * c / kColumns;
    for (int r = 0; r < kRings; ++r) {
      const double el = -kFov + 2.0 * kFov * r / (kRings - 1);
      const Vec3 d_sensor(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Vec3 d = sensor.linear() * d_sensor;
      double t = ray_exit(o, d, room);
      for (const auto& b : solids) t = std::min(t, ray_enter(o, d, b));
      const Vec3 p = t * d_sensor;  // in the sensor frame
      LidarPoint lp;
      lp.x = static_cast<float>(p.x());
      lp.y = static_cast<float>(p.y());
      lp.z = static_cast<float>(p.z());
      lp.time = static_cast<float>(s.period * c / kColumns);
      lp.intensity = 50.0f;
      lp.ring = static_cast<uint16_t>(r);
      lp.column = static_cast<uint16_t>(c);
      s.points.push_back(lp);
    }
  }
  return s;
}

ObstacleMapPtr wall_with_door() {
  VoxelShells w;
  w.box(Vec3(-10, -10, -0.25), Vec3(10, 10, -0.125));
  const Box door{Vec3(-1, -1.5, -1), Vec3(1, 1.5, 3.0)};
  w.box(Vec3(-0.25, -10, 0), Vec3(0.0, 10, 6), &door);
  return w.map();
}

ObstacleMapPtr sealed_box(const Vec3& centre) {
  VoxelShells w;
  w.box(Vec3(-10, -10, -0.25), Vec3(10, 10, -0.125));
  w.box(centre - Vec3::Constant(1.5), centre + Vec3::Constant(1.5));
  return w.map();
}

RegisteredScan wall_scan(const Vec3& origin, double range, double hy, double hz, double t) {
  RegisteredScan s;
  s.t = t;
  s.origin = origin;
  for (double y = -hy; y <= hy + 1e-9; y += 0.05)
    for (double z = -hz; z <= hz + 1e-9; z += 0.05)
      s.points.push_back((origin + Vec3(range, y, z)).cast<float>());
  return s;
}

std::vector<Vec3f> read_pcd_xyz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  size_t points = 0;
  std::string data;
  for (std::string line; data.empty() && std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string key;
    is >> key;
    if (key == "FIELDS") {
      for (std::string f; is >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int v; is >> v;) sizes.push_back(v);
    } else if (key == "TYPE") {
      for (char v; is >> v;) types.push_back(v);
    } else if (key == "COUNT") {
      for (int v; is >> v;) counts.push_back(v);
    } else if (key == "POINTS") {
      is >> points;
    } else if (key == "DATA") {
      is >> data;
    }
  }
  if (data.empty()) throw std::runtime_error(path + ": no DATA line in the PCD header");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    throw std::runtime_error(path + ": FIELDS, SIZE, TYPE and COUNT differ in length");
  int offset[3] = {-1, -1, -1};
  size_t stride = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    for (int a = 0; a < 3; ++a)
      if (fields[i] == std::string(1, "xyz"[a])) {
        if (types[i] != 'F' || sizes[i] != 4 || counts[i] != 1)
          throw std::runtime_error(path + ": field '" + fields[i] + "' is not one float32 (TYPE F, SIZE 4, COUNT 1)");
        offset[a] = static_cast<int>(stride);
      }
    stride += static_cast<size_t>(sizes[i]) * static_cast<size_t>(counts[i]);
  }
  for (int a = 0; a < 3; ++a)
    if (offset[a] < 0) throw std::runtime_error(path + ": no field '" + std::string(1, "xyz"[a]) + "'");
  if (points > 100000000) throw std::runtime_error(path + ": POINTS " + std::to_string(points) + " is not plausible");
  std::vector<Vec3f> out;
  out.reserve(points);
  if (data == "binary") {
    std::vector<char> rec(stride);
    for (size_t k = 0; k < points; ++k) {
      if (!in.read(rec.data(), static_cast<std::streamsize>(stride)))
        throw std::runtime_error(path + ": ends after " + std::to_string(k) + " of " + std::to_string(points) + " points");
      Vec3f p;
      for (int a = 0; a < 3; ++a) std::memcpy(&p[a], rec.data() + offset[a], 4);
      out.push_back(p);
    }
  } else if (data == "ascii") {
    // ASCII rows: one value per field element, in FIELDS order.
    std::vector<size_t> column(3);
    for (int a = 0; a < 3; ++a) {
      size_t col = 0;
      for (size_t i = 0; i < fields.size() && fields[i] != std::string(1, "xyz"[a]); ++i) col += counts[i];
      column[a] = col;
    }
    for (std::string line; out.size() < points && std::getline(in, line);) {
      std::istringstream is(line);
      std::vector<float> v;
      for (float x; is >> x;) v.push_back(x);
      if (v.size() <= *std::max_element(column.begin(), column.end()))
        throw std::runtime_error(path + ": point " + std::to_string(out.size()) + " has too few values");
      out.emplace_back(v[column[0]], v[column[1]], v[column[2]]);
    }
  } else {
    throw std::runtime_error(path + ": DATA " + data + " is not read here (ascii or binary)");
  }
  return out;
}

}  // namespace kestrel::testing::scenes
