#include "kestrel/mixed_pixels.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {
namespace {

/// Is the segment from p to q edge-on to p's beam (within min_angle of it)?
bool edge_on(const Vec3f& p, const Vec3f& q, float cos_min) {
  const Vec3f seg = q - p;
  const float n = p.norm() * seg.norm();
  if (!(n > 0)) return false;
  // The beam runs from the sensor (origin) through p: its direction is p.
  return std::abs(p.dot(seg)) / n > cos_min;
}

}  // namespace

std::vector<uint8_t> mixed_pixels(const Scan& scan, double min_angle) {
  std::vector<uint8_t> flag(scan.points.size(), 0);
  if (!(min_angle > 0) || scan.points.empty()) return flag;
  int rings = 0, columns = 0;
  for (const LidarPoint& p : scan.points) {
    rings = std::max(rings, int(p.ring) + 1);
    columns = std::max(columns, int(p.column) + 1);
  }
  if (columns < 3) return flag;
  // The range image: which point each (ring, column) holds (-1: no return).
  std::vector<int> at(size_t(rings) * size_t(columns), -1);
  for (size_t i = 0; i < scan.points.size(); ++i)
    at[size_t(scan.points[i].ring) * size_t(columns) + scan.points[i].column] = int(i);
  const float cos_min = float(std::cos(min_angle));
  auto xyz = [&](int i) {
    const LidarPoint& p = scan.points[size_t(i)];
    return Vec3f(p.x, p.y, p.z);
  };
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const size_t row = size_t(p.ring) * size_t(columns);
    // The ring closes on itself: the first column's neighbour is the last.
    const int left = at[row + size_t((p.column + columns - 1) % columns)];
    const int right = at[row + size_t((p.column + 1) % columns)];
    const Vec3f c = xyz(int(i));
    if (left >= 0 && right >= 0 && edge_on(c, xyz(left), cos_min) && edge_on(c, xyz(right), cos_min)) {
      flag[i] = 1;
      continue;
    }
    // Across the rings, the same column: horizontal edges (a wall's top).
    if (p.ring == 0 || int(p.ring) + 1 >= rings) continue;
    const int below = at[row - size_t(columns) + p.column], above = at[row + size_t(columns) + p.column];
    if (below >= 0 && above >= 0 && edge_on(c, xyz(below), cos_min) && edge_on(c, xyz(above), cos_min)) flag[i] = 1;
  }
  return flag;
}

}  // namespace kestrel
