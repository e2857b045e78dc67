// The offline commands' input from a recording made with ROS: --bag FILE
// (a ROS 1 bag or an MCAP file) and its topics, as a ScanFeed (scan_feed.hpp).
#include <cstdio>

#include "scan_feed.hpp"
#include "sensor_source.hpp"

namespace kestrel::cli {

namespace {

class RecordingFeed final : public ScanFeed {
 public:
  explicit RecordingFeed(const RecordingInput& in) : in_(in) {
    recordings::SourceOptions o;
    o.lidar_topic = in.lidar_topic;
    o.imu_topic = in.imu_topic;
    o.sweep_period = in.period;
    o.max_gap = in.max_gap;
    source_ = recordings::open_sensor_source(in.file, o);
    meta_.period = in.period;
    meta_.lidar_extrinsic = in.lidar_extrinsic;
    meta_.bin_layout = scanio::BinLayout::Xyzit;  // keeps the per-point times
  }
  bool next(Scan* scan, std::vector<ImuSample>* imu) override {
    imu->clear();
    recordings::SensorEvent e;
    while (source_->next(&e)) {
      for (const std::string& w : source_->take_warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
      if (e.kind == recordings::SensorEvent::Kind::Imu) {
        imu->push_back(e.imu);
        ++imu_count_;
        continue;
      }
      *scan = std::move(e.scan);
      index_ = e.index;
      return true;
    }
    return false;
  }
  std::string where() const override {
    return source_->describe() + ", topic '" + in_.lidar_topic + "', message " + std::to_string(index_);
  }
  std::string imu_where() const override { return source_->describe() + ", topic '" + in_.imu_topic + "'"; }
  size_t size_hint() const override { return 0; }
  const scanio::SequenceMeta& meta() const override { return meta_; }
  scanio::ScanFormat format() const override { return scanio::ScanFormat::Bin; }
  std::string describe() const override { return source_->describe() + ", topic '" + in_.lidar_topic + "'"; }
  size_t imu_count() const override { return imu_count_; }

 private:
  RecordingInput in_;
  std::unique_ptr<recordings::SensorSource> source_;
  scanio::SequenceMeta meta_;
  size_t index_ = 0, imu_count_ = 0;
};

}  // namespace

std::unique_ptr<ScanFeed> open_recording_feed(const RecordingInput& input) {
  return std::make_unique<RecordingFeed>(input);
}

}  // namespace kestrel::cli
