// Sweep assembly (rules in sweep_assembler.hpp).
#include "sweep_assembler.hpp"

namespace kestrel::ouster {

SweepAssembler::SweepAssembler(const SensorInfo& sensor, const SensorClock& clock, double max_time_jump)
    : sensor_(sensor), clock_(clock), projection_(sensor), stamps_("lidar column", max_time_jump) {}

void SweepAssembler::open(uint16_t key, int position, uint64_t ns) {
  active_ = true;
  // Only the stream's first sweep can have begun before we listened.
  fragment_ = first_ && position != 0;
  first_ = false;
  key_ = key;
  last_position_ = -1;
  columns_ = 0;
  scan_ = Scan();
  scan_.period = sensor_.frame_period();
  scan_.stamp = clock_.to_flight(ns) - position * sensor_.column_period();
  scan_.points.reserve(size_t(sensor_.window_columns()) * size_t(sensor_.pixels_per_column));
}

void SweepAssembler::close(std::vector<Scan>* out) {
  active_ = false;
  if (fragment_) {
    ++stats_.fragments_dropped;
    return;
  }
  const int missing = sensor_.window_columns() - columns_;
  if (missing > 0) {
    ++stats_.incomplete_sweeps;
    stats_.missing_columns += uint64_t(missing);
  }
  scan_.seq = stats_.sweeps++;
  out->push_back(std::move(scan_));
  scan_ = Scan();
}

void SweepAssembler::add(const LidarPacket& packet, std::vector<Scan>* out) {
  ++stats_.packets;
  const size_t beams = size_t(sensor_.pixels_per_column);
  const bool window_wraps = sensor_.column_window[0] > sensor_.column_window[1];
  for (size_t c = 0; c < packet.columns.size(); ++c) {
    const ColumnData& col = packet.columns[c];
    const int mid = col.measurement_id;
    if (!sensor_.in_window(mid)) continue;  // outside the azimuth window: never fired
    if (!col.valid) {
      ++stats_.invalid_columns;  // the sensor dropped it: counted missing when the sweep closes
      continue;
    }
    stamps_.check(col.timestamp_ns);
    const int position = sensor_.window_position(mid);
    const uint16_t key = uint16_t(col.frame_id + (window_wraps && mid >= sensor_.column_window[0] ? 1 : 0));
    if (active_ && key != key_) {
      const uint16_t step = uint16_t(key - key_);
      if (step > 1 && step < 0x8000) stats_.lost_sweeps += step - 1u;
      close(out);
    }
    if (!active_) open(key, position, col.timestamp_ns);
    if (position <= last_position_) {
      ++stats_.repeated_columns;
      continue;
    }
    last_position_ = position;
    ++columns_;
    const float t = float(clock_.to_flight(col.timestamp_ns) - scan_.stamp);
    for (size_t b = 0; b < beams; ++b) {
      const ChannelData& ch = packet.channels[c * beams + b];
      if (!projection_.has_return(ch.range_mm)) continue;
      const Vec3 p = projection_.point(int(b), mid, ch.range_mm);
      LidarPoint lp;
      lp.x = float(p.x());
      lp.y = float(p.y());
      lp.z = float(p.z());
      lp.time = t;
      lp.intensity = float(ch.reflectivity);
      lp.ring = projection_.ring(int(b));
      lp.column = uint16_t(position);
      scan_.points.push_back(lp);
    }
  }
}

void SweepAssembler::finish(std::vector<Scan>* out) {
  if (!active_) return;
  if (last_position_ == sensor_.window_columns() - 1) {
    close(out);
  } else {
    active_ = false;
    ++stats_.fragments_dropped;
  }
}

}  // namespace kestrel::ouster
