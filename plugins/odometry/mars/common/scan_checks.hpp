#pragma once
// Boundary checks every odometry plugin applies to an incoming sweep.
#include <cmath>
#include <optional>

#include "kestrel/types.hpp"
#include "kestrel/worker_pool.hpp"

namespace kestrel::odom {

/// Throws std::invalid_argument with a message naming the scan and the
/// problem: no points, a non-finite coordinate or point time, a point time
/// outside [0, 1.5 period], a non-finite or non-positive period, or a stamp
/// not newer than previous_stamp. With a pool the points are checked in
/// blocks on its threads; the message names the same (first) bad point.
void check_scan(const Scan& scan, std::optional<double> previous_stamp, WorkerPool* pool = nullptr);

/// Points [0, count) were checked already (while the sweep was streamed),
/// and first_bad is the first bad one among them, if any.
struct PrecheckedPoints {
  size_t count = 0;
  std::optional<size_t> first_bad;
};
/// The same checks and messages, skipping what `pre` covered.
void check_scan(const Scan& scan, std::optional<double> previous_stamp, WorkerPool* pool,
                const PrecheckedPoints& pre);

/// The per-point test of check_scan: a non-finite coordinate or time, or a
/// time outside [0, tmax] (tmax = 1.5 period, as a float).
inline bool bad_point(const LidarPoint& p, float tmax) {
  return !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.time) ||
         p.time < 0.0f || p.time > tmax;
}
inline float max_point_time(double period) { return static_cast<float>(1.5 * period); }

}  // namespace kestrel::odom
