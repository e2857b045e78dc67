#pragma once
// Replay's input from a recording made with ROS (a ROS 1 bag or an MCAP
// file, tools/recordings): its sweeps and IMU samples streamed into the
// pipeline on the executive's clock, which starts one sweep period before
// the recording's first message (stamps are shifted by that origin; the
// recording's own clock, PTP or free-running, only has to be one clock).
#include <memory>
#include <optional>

#include "kestrel/slots/hardware.hpp"
#include "sensor_source.hpp"

namespace kestrel::replay {

class BagReplay {
 public:
  /// Opens the recording and reads its first message. Throws
  /// std::runtime_error naming the file (a missing topic, an unknown layout).
  BagReplay(const std::string& path, const recordings::SourceOptions& options, double start_offset, Context& ctx);
  /// Hands over every event up to executive time `t_end`.
  void advance(double t_end, SensorSink& sink);
  bool finished() const { return !pending_; }
  Json report() const;

 private:
  void pull();  ///< the next event into pending_, warnings to the log

  std::unique_ptr<recordings::SensorSource> source_;
  Context* ctx_;
  std::optional<recordings::SensorEvent> pending_;
  double origin_ = 0;  ///< recording time at executive time 0
  size_t scans_ = 0, imu_ = 0;
};

}  // namespace kestrel::replay
