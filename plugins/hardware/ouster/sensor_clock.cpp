// Stamp checks for one stream (the time rule is in sensor_clock.hpp).
#include "sensor_clock.hpp"

#include <cstdio>

namespace kestrel::ouster {

namespace {
std::string seconds(uint64_t ns) {
  char b[48];
  std::snprintf(b, sizeof b, "%.9f s", double(ns / 1000000000ull) + double(ns % 1000000000ull) * 1e-9);
  return b;
}
}  // namespace

void StampCheck::check(uint64_t ns) {
  if (seen_) {
    if (ns < last_ns_)
      throw TimeError(stream_ + " timestamp went backwards from " + seconds(last_ns_) + " to " + seconds(ns) +
                      " (by " + std::to_string(double(last_ns_ - ns) * 1e-9) +
                      " s): the sensor rebooted or its clock was reset (timestamp_mode, PTP lock)");
    if (max_jump_ns_ > 0 && double(ns - last_ns_) > max_jump_ns_)
      throw TimeError(stream_ + " timestamp jumped from " + seconds(last_ns_) + " to " + seconds(ns) + " (" +
                      std::to_string(double(ns - last_ns_) * 1e-9) + " s, more than max_time_jump " +
                      std::to_string(max_jump_ns_ * 1e-9) + " s): the clock was stepped or the stream stalled");
  }
  seen_ = true;
  last_ns_ = ns;
}

}  // namespace kestrel::ouster
