#pragma once
// An axis-aligned room for the Ouster tests: the sensor sees only its six
// faces, so every return can be checked against the face it lies on.
#include <algorithm>
#include <cmath>
#include <limits>

#include "kestrel/types.hpp"

namespace kestrel::ouster::testing {

struct BoxScene {
  Vec3 min = Vec3(-7, -4, -1.5), max = Vec3(5, 6, 2.5);  // off-centre: no mirror symmetry about the sensor

  double range(const Vec3& o, const Vec3& d) const {
    double r = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      if (std::abs(d[a]) > 1e-12) r = std::min(r, ((d[a] > 0 ? max[a] : min[a]) - o[a]) / d[a]);
    return r;
  }
  double distance_to_faces(const Vec3& p) const {
    return std::min({std::abs(p.x() - min.x()), std::abs(p.x() - max.x()), std::abs(p.y() - min.y()),
                     std::abs(p.y() - max.y()), std::abs(p.z() - min.z()), std::abs(p.z() - max.z())});
  }
};

}  // namespace kestrel::ouster::testing
