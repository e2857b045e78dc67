#pragma once
// Boundary checks every odometry plugin applies to an incoming sweep.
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

}  // namespace kestrel::odom
