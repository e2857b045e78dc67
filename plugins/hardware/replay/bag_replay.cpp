#include "bag_replay.hpp"

namespace kestrel::replay {

BagReplay::BagReplay(const std::string& path, const recordings::SourceOptions& options, double start_offset,
                     Context& ctx)
    : source_(recordings::open_sensor_source(path, options)), ctx_(&ctx) {
  pull();
  if (!pending_) throw std::runtime_error(source_->describe() + " holds no messages on its topics");
  origin_ = pending_->time() - options.sweep_period + start_offset;
}

void BagReplay::pull() {
  recordings::SensorEvent e;
  if (source_->next(&e)) pending_ = std::move(e);
  else pending_.reset();
  for (const std::string& w : source_->take_warnings()) ctx_->log(LogLevel::Warn, w);
}

void BagReplay::advance(double t_end, SensorSink& sink) {
  while (pending_ && pending_->time() - origin_ <= t_end) {
    recordings::SensorEvent& e = *pending_;
    if (e.time() - origin_ >= 0) {  // before the start offset: skipped
      if (e.kind == recordings::SensorEvent::Kind::Imu) {
        e.imu.t -= origin_;
        sink.on_imu(e.imu);
        ++imu_;
      } else {
        e.scan.stamp -= origin_;
        sink.on_scan(std::make_shared<Scan>(std::move(e.scan)));
        ++scans_;
      }
    }
    pull();
  }
}

Json BagReplay::report() const {
  return {{"source", source_->describe()}, {"scans_replayed", scans_}, {"imu_replayed", imu_},
          {"clock_origin", origin_}};
}

}  // namespace kestrel::replay
