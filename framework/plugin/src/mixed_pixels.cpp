#include "kestrel/mixed_pixels.hpp"

#include <algorithm>
#include <cmath>

#include "range_image.hpp"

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
  const RangeImage image(scan);
  if (image.columns() < 3) return flag;
  const float cos_min = float(std::cos(min_angle));
  auto xyz = [&](int i) { return point_xyz(scan.points[size_t(i)]); };
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const int ring = p.ring, column = p.column;
    const int left = image.at(ring, column - 1), right = image.at(ring, column + 1);
    const Vec3f c = xyz(int(i));
    if (left >= 0 && right >= 0 && edge_on(c, xyz(left), cos_min) && edge_on(c, xyz(right), cos_min)) {
      flag[i] = 1;
      continue;
    }
    // Across the rings, the same column: horizontal edges (a wall's top).
    const int below = image.at(ring - 1, column), above = image.at(ring + 1, column);
    if (below >= 0 && above >= 0 && edge_on(c, xyz(below), cos_min) && edge_on(c, xyz(above), cos_min)) flag[i] = 1;
  }
  return flag;
}

}  // namespace kestrel
