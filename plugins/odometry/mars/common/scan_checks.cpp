#include "scan_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kestrel::odom {

void check_scan(const Scan& scan, std::optional<double> previous_stamp, WorkerPool* pool) {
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
  const float tmax = static_cast<float>(1.5 * scan.period);
  auto bad = [&](const LidarPoint& p) {
    return !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.time) ||
           p.time < 0.0f || p.time > tmax;
  };
  // The first bad point of each block; the first block with one names it.
  constexpr size_t kBlock = 16384;
  const size_t n = scan.points.size();
  const int blocks = static_cast<int>((n + kBlock - 1) / kBlock);
  std::vector<size_t> first_bad(static_cast<size_t>(blocks), n);
  parallel_for(pool, blocks, [&](int b, int) {
    const size_t end = std::min(n, (static_cast<size_t>(b) + 1) * kBlock);
    for (size_t k = static_cast<size_t>(b) * kBlock; k < end; ++k)
      if (bad(scan.points[k])) {
        first_bad[static_cast<size_t>(b)] = k;
        return;
      }
  });
  for (const size_t k : first_bad) {
    if (k == n) continue;
    const LidarPoint& p = scan.points[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail("point " + std::to_string(k) + " has a NaN or infinite coordinate");
    fail("point " + std::to_string(k) + " has time " + std::to_string(p.time) + " s outside the sweep [0, 1.5 period]");
  }
}

}  // namespace kestrel::odom
