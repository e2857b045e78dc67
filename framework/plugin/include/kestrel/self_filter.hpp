#pragma once
// The airframe's own returns kept out of a map: a real LiDAR under a
// multirotor sees its props and legs a few decimetres away, in every sweep.
// Inserted, they would mark the vehicle's own position occupied and leave a
// trail of obstacles behind it. Mapping plugins call this before inserting.
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel {

/// The points of `scan` farther than `radius` from its origin, in `kept`
/// (cleared first). Returns `scan.points` itself when radius <= 0.
inline const std::vector<Vec3f>& beyond_self(const RegisteredScan& scan, double radius, std::vector<Vec3f>& kept) {
  if (radius <= 0.0) return scan.points;
  const float r2 = float(radius * radius);
  const Vec3f o = scan.origin.cast<float>();
  kept.clear();
  for (const Vec3f& p : scan.points)
    if ((p - o).squaredNorm() > r2) kept.push_back(p);
  return kept;
}

}  // namespace kestrel
