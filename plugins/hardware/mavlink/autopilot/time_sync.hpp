#pragma once
// The autopilot's clock against the host's, from MAVLink's TIMESYNC
// exchange: Kestrel sends (tc1 = 0, ts1 = host ns); the autopilot answers
// (tc1 = its ns, ts1 = the same ts1). With the round trip r, the autopilot
// read its clock about r/2 after ts1. The offset kept is the one of the
// quickest of the recent round trips (a slow one measures the queue, not the
// clocks), and answers slower than `max_rtt` are refused outright.
#include <cstdint>
#include <deque>
#include <optional>

namespace kestrel::mavlink {

class TimeSync {
 public:
  explicit TimeSync(int64_t max_rtt_ns = 10'000'000, size_t window = 16) : max_rtt_(max_rtt_ns), window_(window) {}
  /// An answer to our request sent at ts1, arrived at host time `now`.
  void answer(int64_t tc1, int64_t ts1, int64_t now) {
    const int64_t rtt = now - ts1;
    if (rtt < 0 || rtt > max_rtt_) {
      ++refused_;
      return;
    }
    samples_.push_back({rtt, tc1 - (ts1 + rtt / 2)});
    if (samples_.size() > window_) samples_.pop_front();
    const Sample* best = &samples_.front();
    for (const Sample& s : samples_)
      if (s.rtt < best->rtt) best = &s;
    offset_ = best->offset;
    rtt_ = best->rtt;
  }
  /// Autopilot ns minus host ns, once an answer came.
  std::optional<int64_t> offset() const { return offset_; }
  int64_t rtt() const { return rtt_; }
  size_t refused() const { return refused_; }
  /// Host ns of an autopilot time, given the offset.
  int64_t host_of(int64_t autopilot_ns) const { return autopilot_ns - *offset_; }

 private:
  struct Sample {
    int64_t rtt, offset;
  };
  int64_t max_rtt_;
  size_t window_;
  std::deque<Sample> samples_;
  std::optional<int64_t> offset_;
  int64_t rtt_ = 0;
  size_t refused_ = 0;
};

}  // namespace kestrel::mavlink
