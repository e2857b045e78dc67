#include "map_truth.hpp"

#include <algorithm>
#include <cmath>

#include "flight_metrics.hpp"

namespace kestrel {

MapTruthSample check_map_truth(const ObstacleMap& map, const GroundTruthSource& truth, const Iso3& T_world_map,
                               const Vec3& vehicle, size_t cap) {
  MapTruthSample s;
  const std::vector<Vec3f>& centres = map.centres();
  if (centres.empty()) return s;
  const double threshold = 2.0 * map.resolution();
  auto phantom = [&](const Vec3f& c) {
    const double d = truth.distance_to_geometry(T_world_map * c.cast<double>(), threshold);
    return std::isfinite(d) && d >= threshold;
  };
  const float near2 = float(MapTruthMetric::kNearRadius * MapTruthMetric::kNearRadius);
  const Vec3f v = (T_world_map.inverse() * vehicle).cast<float>();  // in the map's frame, as the centres
  const size_t step = std::max<size_t>(1, centres.size() / cap);
  for (size_t i = 0; i < centres.size(); ++i) {
    const bool near = (centres[i] - v).squaredNorm() <= near2;
    const bool sampled = i % step == 0;
    if (!(sampled || (near && s.near_checked < cap))) continue;
    const bool p = phantom(centres[i]);
    if (sampled) {
      ++s.checked;
      s.phantoms += p;
    }
    if (near) {
      ++s.near_checked;
      s.near_phantoms += p;
    }
  }
  return s;
}

bool MapTruthMetric::due(double t) {
  if (t - last_ < kPeriod) return false;
  last_ = t;
  return true;
}

void MapTruthMetric::add(const MapTruthSample& s) {
  if (s.checked) share_.push_back(double(s.phantoms) / double(s.checked));
  if (s.near_checked) near_share_.push_back(double(s.near_phantoms) / double(s.near_checked));
  max_near_phantoms_ = std::max(max_near_phantoms_, s.near_phantoms);
}

Json MapTruthMetric::summary() const {
  if (share_.empty()) return Json(nullptr);
  const Percentiles all = percentiles(share_), near = percentiles(near_share_);
  return {{"share_median", all.median},     {"share_max", all.max},
          {"near_share_median", near.median}, {"near_share_max", near.max},
          {"near_phantoms_max", max_near_phantoms_}, {"checks", all.count}};
}

}  // namespace kestrel
