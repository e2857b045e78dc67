#include "kestrel/isolated_returns.hpp"

#include <algorithm>
#include <cmath>

#include "range_image.hpp"

namespace kestrel {

namespace {

/// The +-2 window's offsets (ring, column), nearest first: a surface's return
/// finds its neighbours among the first few and stops looking.
struct Offset {
  int dr, dc;
};
constexpr Offset kOffsets[] = {{0, -1}, {0, 1},  {-1, 0},  {1, 0},  {-1, -1}, {-1, 1}, {1, -1}, {1, 1},
                               {0, -2}, {0, 2},  {-2, 0},  {2, 0},  {-1, -2}, {-1, 2}, {1, -2}, {1, 2},
                               {-2, -1}, {-2, 1}, {2, -1}, {2, 1},  {-2, -2}, {-2, 2}, {2, -2}, {2, 2}};

}  // namespace

std::vector<uint8_t> isolated_returns(const Scan& scan, const IsolatedReturnFilter& f) {
  std::vector<uint8_t> flag(scan.points.size(), 0);
  if (f.min_neighbours <= 0 || scan.points.empty()) return flag;
  const RangeImage image(scan);
  const int columns = image.columns(), rings = image.rings();
  if (columns < 5) return flag;
  const float alpha = float(2 * M_PI / columns);
  const float r_min = float(f.min_radius), beta = float(f.radius_factor);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const Vec3f c = point_xyz(p);
    const float r = std::max(r_min, beta * c.norm() * alpha);
    const float r2 = r * r;
    int found = 0;
    for (const Offset& o : kOffsets) {
      const int ring = int(p.ring) + o.dr;
      if (ring < 0 || ring >= rings) continue;
      int col = int(p.column) + o.dc;  // the ring closes on itself
      if (col < 0) col += columns;
      else if (col >= columns) col -= columns;
      const int j = image.at_inside(ring, col);
      if (j >= 0 && (point_xyz(scan.points[size_t(j)]) - c).squaredNorm() <= r2 && ++found >= f.min_neighbours) break;
    }
    flag[i] = found < f.min_neighbours;
  }
  return flag;
}

}  // namespace kestrel
