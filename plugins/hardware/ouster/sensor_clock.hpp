#pragma once
// Sensor time and flight time. Every Ouster stamp (column timestamps, IMU
// read times) is the sensor's own clock in ns, set by timestamp_mode:
//   TIME_FROM_INTERNAL_OSC    free-running: counts from power-on
//   TIME_FROM_SYNC_PULSE_IN   counts from the last sync pulse (a GPS PPS)
//   TIME_FROM_PTP_1588        the PTP grandmaster's time (TAI or UTC, as it serves)
// Kestrel does not trust any of them to be the host's clock. The rule is one
// offset for the whole stream: the first packet's sensor time maps to a
// chosen flight time (0 for a pcap; the flight clock when the first packet
// arrives for a live sensor), and every later stamp keeps its distance from
// it, so intervals are the sensor's (exact) and only the origin is the
// host's. A PTP-synchronised sensor keeps its absolute time in
// SensorClock::origin_ns() (ouster plugin report: sensor_time_origin_ns).
#include <cstdint>
#include <stdexcept>
#include <string>

namespace kestrel::ouster {

/// Stamps that went backwards or jumped.
struct TimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class SensorClock {
 public:
  bool started() const { return started_; }
  /// Maps sensor time `ns` to flight time `t` from now on.
  void start(uint64_t ns, double t) {
    origin_ns_ = ns;
    origin_t_ = t;
    started_ = true;
  }
  double to_flight(uint64_t ns) const {
    // Signed difference first: a double holds ns since 1970 only to ~0.2 us.
    return origin_t_ + double(int64_t(ns - origin_ns_)) * 1e-9;
  }
  uint64_t origin_ns() const { return origin_ns_; }

 private:
  bool started_ = false;
  uint64_t origin_ns_ = 0;
  double origin_t_ = 0;
};

/// One stream's stamps (the lidar columns, or the IMU): each must be at or
/// after the one before and at most max_jump later. Throws TimeError naming
/// the stream and both stamps otherwise.
class StampCheck {
 public:
  StampCheck(std::string stream, double max_jump_s) : stream_(std::move(stream)), max_jump_ns_(max_jump_s * 1e9) {}
  void check(uint64_t ns);
  bool seen() const { return seen_; }

 private:
  std::string stream_;
  double max_jump_ns_;
  bool seen_ = false;
  uint64_t last_ns_ = 0;
};

}  // namespace kestrel::ouster
