#pragma once
// What a real sensor's sweep needs before an odometry sees it: returns it
// gives but no registration should use. Each is a parameter, with the
// default an Ouster OS0 on a multirotor needs:
//   - invalid returns: a non-finite coordinate (an organised cloud's
//     missing pixel), an exact zero (Ouster's "no return"), and an exact
//     duplicate of the previous return (a dual-return sensor repeating its
//     strongest); dropped, not an error;
//   - returns nearer than the minimum range (the sensor's blind zone, 0.3 m,
//     where the window and the mount give phantom points);
//   - returns inside the airframe's box in base_link (props, legs, arms,
//     payload: they move with the vehicle and would pin the odometry to it);
//   - optionally, returns with no surface around them (smoke, dust: the
//     framework's Dynamic Radius Outlier Removal, kestrel/isolated_returns.hpp),
//     which a registration would take for a wall moving with the vehicle;
//   - an optional voxel downsample (one return per voxel, the first fired,
//     so its time is a real one), for sensors denser than the odometry needs.
// A non-finite point time stays an error (check_scan): it is the driver's.
#include <cstddef>

#include "kestrel/isolated_returns.hpp"
#include "kestrel/types.hpp"

namespace kestrel::odom {

struct InputFilterConfig {
  bool drop_invalid = true;
  double min_range = 0.3;  ///< m, 0: none
  /// The airframe in base_link; no box when any min exceeds its max.
  Vec3 self_min = Vec3(-0.25, -0.2, -0.05), self_max = Vec3(0.25, 0.2, 0.12);
  double voxel = 0.0;  ///< m, 0: no downsample
  IsolatedReturnFilter isolated;  ///< min_neighbours 0: off
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// What the filter dropped, summed over sweeps.
struct FilterCounts {
  size_t invalid = 0, near = 0, airframe = 0, isolated = 0, voxel = 0;
  size_t total() const { return invalid + near + airframe + isolated + voxel; }
};

/// True if anything was dropped: *out then holds the kept points in their
/// order, with stamp, period and seq of `in`. False: *out is untouched and
/// `in` is to be used as it is (no copy in the common case).
bool filter_scan(const Scan& in, const InputFilterConfig& cfg, const Iso3& T_base_lidar, Scan* out,
                 FilterCounts* counts);

}  // namespace kestrel::odom
