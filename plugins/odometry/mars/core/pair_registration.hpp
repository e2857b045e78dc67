#pragma once
// Two scans registered on their own (Odometry::register_scans, `kestrel
// register`): the target's points become a local surfel map held still at
// the target's pose, and the source gets a spline of its own, every control
// point free, started at the guess. The coarse-to-fine alignment
// (coarse_align.hpp) brings it into the rounds' basin, the spline rounds
// (registration.hpp) finish it, each source point at its own time: a raw
// sweep is deskewed against the target as it is registered.
#include <vector>

#include "coarse_align.hpp"
#include "kestrel/types.hpp"
#include "mars_config.hpp"

namespace kestrel::mars {

struct PairRegistration {
  /// base_link of the source at source.stamp in base_link of the target.
  Iso3 T_target_source = Iso3::Identity();
  Mat6 covariance = Mat6::Identity();  ///< [position, rotation], target frame
  bool degenerate = false;
  std::string note;
  CoarseAlignment coarse;
  RegistrationResult fine;
};

/// Throws std::invalid_argument for bad scans (odom::check_scan), naming
/// which of the two it is. With `source_in_target`, the source's points in
/// the target's base_link, each at its own time (index-aligned).
PairRegistration register_pair(const MarsConfig& cfg, const Iso3& T_base_lidar, const Scan& target,
                               const Scan& source, const Iso3& initial, std::vector<Vec3f>* source_in_target);

}  // namespace kestrel::mars
