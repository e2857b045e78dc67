#pragma once
// A sweep as its range image: which point each (ring, column) holds. The
// scan filters look at a point's neighbours on the sensor's own grid, which
// costs a lookup where a k-d tree would cost a search.
#include <algorithm>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel {

class RangeImage {
 public:
  explicit RangeImage(const Scan& scan) {
    for (const LidarPoint& p : scan.points) {
      rings_ = std::max(rings_, int(p.ring) + 1);
      columns_ = std::max(columns_, int(p.column) + 1);
    }
    at_.assign(size_t(rings_) * size_t(columns_), -1);
    for (size_t i = 0; i < scan.points.size(); ++i)
      at_[size_t(scan.points[i].ring) * size_t(columns_) + scan.points[i].column] = int(i);
  }
  int rings() const { return rings_; }
  int columns() const { return columns_; }
  /// The point at (ring, column), -1 for none; the ring closes on itself, so
  /// any column is taken modulo columns(). Rings outside the image: -1.
  int at(int ring, int column) const {
    if (ring < 0 || ring >= rings_ || columns_ == 0) return -1;
    const int c = ((column % columns_) + columns_) % columns_;
    return at_[size_t(ring) * size_t(columns_) + size_t(c)];
  }
  /// at() for a ring and column already inside the image (no checks: the hot loops').
  int at_inside(int ring, int column) const { return at_[size_t(ring) * size_t(columns_) + size_t(column)]; }

 private:
  int rings_ = 0, columns_ = 0;
  std::vector<int> at_;
};

inline Vec3f point_xyz(const LidarPoint& p) { return Vec3f(p.x, p.y, p.z); }

}  // namespace kestrel
