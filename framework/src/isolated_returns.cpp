#include "kestrel/isolated_returns.hpp"

#include <algorithm>
#include <cmath>

#include "range_image.hpp"

namespace kestrel {

std::vector<uint8_t> isolated_returns(const Scan& scan, const IsolatedReturnFilter& f) {
  std::vector<uint8_t> flag(scan.points.size(), 0);
  if (f.min_neighbours <= 0 || scan.points.empty()) return flag;
  const RangeImage image(scan);
  if (image.columns() < 5) return flag;
  const float alpha = float(2 * M_PI / image.columns());
  constexpr int kReach = 2;  // rings and columns searched either side
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const Vec3f c = point_xyz(p);
    const float r = std::max(float(f.min_radius), float(f.radius_factor) * c.norm() * alpha);
    const float r2 = r * r;
    int found = 0;
    for (int dr = -kReach; dr <= kReach && found < f.min_neighbours; ++dr) {
      for (int dc = -kReach; dc <= kReach && found < f.min_neighbours; ++dc) {
        if (dr == 0 && dc == 0) continue;
        const int j = image.at(int(p.ring) + dr, int(p.column) + dc);
        if (j >= 0 && (point_xyz(scan.points[size_t(j)]) - c).squaredNorm() <= r2) ++found;
      }
    }
    flag[i] = found < f.min_neighbours;
  }
  return flag;
}

}  // namespace kestrel
