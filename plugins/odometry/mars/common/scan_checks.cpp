#include "scan_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kestrel::odom {

void check_scan(const Scan& scan, std::optional<double> previous_stamp, WorkerPool* pool) {
  check_scan(scan, previous_stamp, pool, PrecheckedPoints{});
}

void check_scan(const Scan& scan, std::optional<double> previous_stamp, WorkerPool* pool,
                const PrecheckedPoints& pre) {
  auto fail = [&](const std::string& what) {
    std::ostringstream os;
    os.precision(9);
    os << "odometry: scan seq " << scan.seq << " (stamp " << scan.stamp << "): " << what;
    throw std::invalid_argument(os.str());
  };
  if (!std::isfinite(scan.stamp)) fail("stamp is not finite");
  if (!std::isfinite(scan.period) || scan.period <= 0.0) fail("period must be finite and > 0");
  if (scan.points.empty()) fail("scan has no points");
  if (previous_stamp && !(scan.stamp > *previous_stamp)) {
    std::ostringstream os;
    os.precision(9);
    os << "stamp is not newer than the previous scan's (" << *previous_stamp << "): scans out of time order";
    fail(os.str());
  }
  const float tmax = max_point_time(scan.period);
  // The first bad point of each block; the first block with one names it.
  const size_t n = scan.points.size();
  const size_t from = std::min(pre.count, n);
  constexpr size_t kBlock = 16384;
  const int blocks = static_cast<int>((n - from + kBlock - 1) / kBlock);
  std::vector<size_t> first_bad(static_cast<size_t>(blocks) + 1, n);
  if (pre.first_bad && *pre.first_bad < from) {
    first_bad[0] = *pre.first_bad;
  } else {
    parallel_for(pool, blocks, [&](int b, int) {
      const size_t begin = from + static_cast<size_t>(b) * kBlock, end = std::min(n, begin + kBlock);
      for (size_t k = begin; k < end; ++k)
        if (bad_point(scan.points[k], tmax)) {
          first_bad[static_cast<size_t>(b) + 1] = k;
          return;
        }
    });
  }
  for (const size_t k : first_bad) {
    if (k == n) continue;
    const LidarPoint& p = scan.points[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail("point " + std::to_string(k) + " has a NaN or infinite coordinate");
    fail("point " + std::to_string(k) + " has time " + std::to_string(p.time) + " s outside the sweep [0, 1.5 period]");
  }
}

}  // namespace kestrel::odom
