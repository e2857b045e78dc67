// An Ouster pcap capture as a ScanFeed (see scan_feed.hpp). A first pass
// over the capture counts its sweeps and finds any error before the first
// scan is used; the second streams it. Neither holds more than a sweep.
#include <deque>
#include <stdexcept>

#include "scan_feed.hpp"

#ifdef KESTREL_WITH_OUSTER
#include "ouster_source.hpp"
#endif

namespace kestrel::cli {

#ifdef KESTREL_WITH_OUSTER
namespace {

class PcapFeed final : public ScanFeed {
 public:
  PcapFeed(const std::string& pcap, const std::string& metadata) {
    config_.input = ouster::OusterSourceConfig::Input::Pcap;
    config_.pcap = pcap;
    config_.metadata = metadata;
    check_capture();
    src_ = std::make_unique<ouster::OusterSource>(config_);
  }

  bool next(Scan* scan, std::vector<ImuSample>* imu) override {
    imu->clear();
    if (index_ >= count_) return false;
    // A sweep is complete before every IMU packet stamped up to its end has
    // been read: decode on until a later sample or a later sweep shows up.
    while (more_ && (scans_.empty() || !read_past(scans_.front().end_time()))) {
      std::vector<Scan> scans;
      std::vector<ImuSample> samples;
      more_ = src_->step(&scans, &samples);
      for (Scan& s : scans) scans_.push_back(std::move(s));
      for (const ImuSample& s : samples) imu_.push_back(s);
    }
    ++index_;
    if (scans_.empty()) throw std::runtime_error(where() + ": the capture ended early (it changed since it was opened?)");
    *scan = std::move(scans_.front());
    scans_.pop_front();
    scan->seq = index_ - 1;
    for (; !imu_.empty() && imu_.front().t <= scan->end_time(); imu_.pop_front()) imu->push_back(imu_.front());
    return true;
  }
  std::string where() const override { return "pcap '" + config_.pcap + "', sweep " + std::to_string(index_); }
  std::string imu_where() const override { return "pcap '" + config_.pcap + "', IMU packets"; }
  size_t size_hint() const override { return count_; }
  const scanio::SequenceMeta& meta() const override { return meta_; }
  scanio::ScanFormat format() const override { return scanio::ScanFormat::Pcd; }
  std::string describe() const override { return summary_; }
  size_t imu_count() const override { return imu_count_; }

 private:
  // The first pass: the sweep count, the IMU count, and every error the capture holds.
  void check_capture() {
    ouster::OusterSource src(config_);
    std::vector<Scan> scans;
    std::vector<ImuSample> imu;
    for (bool more = true; more; scans.clear(), imu.clear()) {
      more = src.step(&scans, &imu);
      count_ += scans.size();
      imu_count_ += imu.size();
    }
    if (count_ == 0)
      throw std::runtime_error("pcap '" + config_.pcap + "' holds no whole sweep on lidar port " +
                               std::to_string(ouster::lidar_port_of(config_, src.sensor())) +
                               " (is it a capture of that sensor?)");
    meta_.period = src.sensor().frame_period();
    meta_.bin_layout = scanio::BinLayout::Xyzit;
    const ouster::SweepStats& st = src.sweep_stats();
    summary_ = std::to_string(count_) + " sweeps of " + std::to_string(src.sensor().columns_per_frame) + "x" +
               std::to_string(src.sensor().rate_hz) + " " + ouster::to_string(src.sensor().profile) + " in pcap " +
               config_.pcap + " (" + std::to_string(imu_count_) + " IMU samples, " +
               std::to_string(st.missing_columns) + " columns missing, " + std::to_string(st.lost_sweeps) +
               " sweeps lost)";
  }
  bool read_past(double t) const { return scans_.size() > 1 || (!imu_.empty() && imu_.back().t > t); }

  ouster::OusterSourceConfig config_;
  scanio::SequenceMeta meta_;
  size_t count_ = 0, imu_count_ = 0, index_ = 0;
  std::string summary_;
  std::unique_ptr<ouster::OusterSource> src_;
  bool more_ = true;
  std::deque<Scan> scans_;     ///< decoded, not yet handed over
  std::deque<ImuSample> imu_;  ///< likewise
};

}  // namespace

std::unique_ptr<ScanFeed> open_pcap_feed(const std::string& pcap, const std::string& metadata) {
  return std::make_unique<PcapFeed>(pcap, metadata);
}
#else
std::unique_ptr<ScanFeed> open_pcap_feed(const std::string& pcap, const std::string&) {
  throw std::runtime_error("cannot read pcap '" + pcap +
                           "': this kestrel was built without the Ouster input (libpcap-dev was not found)");
}
#endif

}  // namespace kestrel::cli
