#include "input_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace kestrel::odom {

void InputFilterConfig::validate() const {
  if (!(std::isfinite(min_range) && min_range >= 0.0))
    throw std::invalid_argument("input filter: min_range must be >= 0");
  if (!self_min.allFinite() || !self_max.allFinite())
    throw std::invalid_argument("input filter: the airframe box corners must be finite");
  if (!(std::isfinite(voxel) && voxel >= 0.0)) throw std::invalid_argument("input filter: voxel must be >= 0");
  if (isolated.min_neighbours < 0) throw std::invalid_argument("input filter: isolated_neighbours must be >= 0");
}

namespace {
enum class Verdict { Keep, Invalid, Near, Airframe, Isolated };

struct Tests {
  const InputFilterConfig& cfg;
  Iso3 T_base_lidar;
  bool box;
  double box_reach2;  ///< squared distance from the LiDAR to the box's farthest corner: farther points skip the box test
  Verdict operator()(const LidarPoint& p, const LidarPoint* previous) const {
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    if (cfg.drop_invalid) {
      if (!finite || (p.x == 0.0f && p.y == 0.0f && p.z == 0.0f)) return Verdict::Invalid;
      if (previous && p.x == previous->x && p.y == previous->y && p.z == previous->z) return Verdict::Invalid;
    }
    if (!finite) return Verdict::Keep;  // not ours to drop: check_scan names it
    const Vec3 x(p.x, p.y, p.z);
    if (cfg.min_range > 0.0 && x.squaredNorm() < cfg.min_range * cfg.min_range) return Verdict::Near;
    if (box && x.squaredNorm() <= box_reach2) {
      const Vec3 b = T_base_lidar * x;
      if ((b.array() >= cfg.self_min.array()).all() && (b.array() <= cfg.self_max.array()).all())
        return Verdict::Airframe;
    }
    return Verdict::Keep;
  }
};

struct VoxelKey {
  int64_t operator()(const LidarPoint& p, double inv) const {
    const auto c = [&](float v) { return static_cast<int64_t>(std::floor(v * inv)) & 0x1fffff; };
    return (c(p.x) << 42) | (c(p.y) << 21) | c(p.z);
  }
};
}  // namespace

bool filter_scan(const Scan& in, const InputFilterConfig& cfg, const Iso3& T_base_lidar, Scan* out,
                 FilterCounts* counts) {
  double reach2 = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? cfg.self_max.x() : cfg.self_min.x(), (c & 2) ? cfg.self_max.y() : cfg.self_min.y(),
                      (c & 4) ? cfg.self_max.z() : cfg.self_min.z());
    reach2 = std::max(reach2, (T_base_lidar.inverse() * corner).squaredNorm());
  }
  const Tests test{cfg, T_base_lidar, (cfg.self_min.array() <= cfg.self_max.array()).all(), reach2};
  // Isolation is a property of a return's neighbours on the range image, so
  // it is decided for the whole sweep first.
  const std::vector<uint8_t> isolated = isolated_returns(in, cfg.isolated);
  auto verdict = [&](size_t k) {
    const Verdict v = test(in.points[k], k > 0 ? &in.points[k - 1] : nullptr);
    return v == Verdict::Keep && isolated[k] ? Verdict::Isolated : v;
  };
  // A first pass only looks: most sweeps of a well-mounted sensor keep every point.
  size_t first_drop = in.points.size();
  for (size_t k = 0; k < in.points.size(); ++k)
    if (verdict(k) != Verdict::Keep) {
      first_drop = k;
      break;
    }
  if (first_drop == in.points.size() && cfg.voxel <= 0.0) return false;

  out->seq = in.seq;
  out->stamp = in.stamp;
  out->period = in.period;
  out->points.clear();
  out->points.reserve(in.points.size());
  std::unordered_set<int64_t> seen;
  const double inv = cfg.voxel > 0.0 ? 1.0 / cfg.voxel : 0.0;
  for (size_t k = 0; k < in.points.size(); ++k) {
    const LidarPoint& p = in.points[k];
    const Verdict v = k < first_drop ? Verdict::Keep : verdict(k);
    if (v == Verdict::Invalid) ++counts->invalid;
    if (v == Verdict::Near) ++counts->near;
    if (v == Verdict::Airframe) ++counts->airframe;
    if (v == Verdict::Isolated) ++counts->isolated;
    if (v != Verdict::Keep) continue;
    if (inv > 0.0 && std::isfinite(p.x) && !seen.insert(VoxelKey{}(p, inv)).second) {
      ++counts->voxel;
      continue;
    }
    out->points.push_back(p);
  }
  return out->points.size() != in.points.size();
}

}  // namespace kestrel::odom
