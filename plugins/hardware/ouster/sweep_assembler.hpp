#pragma once
// Lidar packets -> sweeps (kestrel::Scan). A sweep is one frame: a new one
// starts whenever the frame id changes (it wraps at 65536; with a column
// window that wraps past measurement id 0 the columns before the wrap count
// to the next frame id, so that a sweep stays one contiguous stretch of
// firing). Each point's time is its column's timestamp: the sweep's stamp is
// where its window's first column falls (the first column received, less the
// columns before it at the nominal column period), so a sweep whose first
// packet was lost keeps the same stamp grid. Points are in the sensor frame.
//
// Lost data is counted, never guessed: a dropped packet leaves a sweep short
// of columns (missing_columns), a frame id that skips counts lost sweeps. The
// fragment under way when a stream starts and the one left when it ends are
// not sweeps and are dropped (fragments_dropped). Column timestamps that go
// backwards or jump throw TimeError (sensor_clock.hpp).
#include <cstdint>
#include <vector>

#include "beam_projection.hpp"
#include "lidar_packet.hpp"
#include "sensor_clock.hpp"

namespace kestrel::ouster {

struct SweepStats {
  uint64_t packets = 0;
  uint64_t sweeps = 0;             ///< emitted
  uint64_t incomplete_sweeps = 0;  ///< emitted with columns missing
  uint64_t missing_columns = 0;    ///< in the emitted sweeps
  uint64_t lost_sweeps = 0;        ///< frame ids skipped entirely
  uint64_t fragments_dropped = 0;  ///< partial sweeps at the stream's start and end
  uint64_t invalid_columns = 0;    ///< inside the window with the status "not valid"
  uint64_t repeated_columns = 0;   ///< at or before a column the sweep already has (dropped)
};

class SweepAssembler {
 public:
  /// `clock` must be started before the first add(); `max_time_jump` (s)
  /// bounds the step between two columns' timestamps (0: unbounded).
  SweepAssembler(const SensorInfo& sensor, const SensorClock& clock, double max_time_jump = 1.0);
  /// Adds a packet's columns; a sweep the packet finished is appended to `out`.
  void add(const LidarPacket& packet, std::vector<Scan>* out);
  /// End of the stream: the sweep under way is emitted if it reached the
  /// window's last column, else dropped as a fragment.
  void finish(std::vector<Scan>* out);
  const SweepStats& stats() const { return stats_; }

 private:
  void open(uint16_t key, int position, uint64_t ns);
  void close(std::vector<Scan>* out);

  const SensorInfo& sensor_;
  const SensorClock& clock_;
  BeamProjection projection_;
  StampCheck stamps_;
  SweepStats stats_;
  bool active_ = false, first_ = true, fragment_ = false;
  uint16_t key_ = 0;
  int last_position_ = -1, columns_ = 0;
  Scan scan_;
};

}  // namespace kestrel::ouster
