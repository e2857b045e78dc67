// An Ouster capture as a ScanSource (see pcap_scan_source.hpp). Sweeps are
// streamed, never all held: going back re-reads the capture from its start.
#include "pcap_scan_source.hpp"

#include <deque>
#include <stdexcept>

#ifdef KESTREL_WITH_OUSTER
#include "ouster_source.hpp"
#endif

namespace kestrel::cli {

#ifdef KESTREL_WITH_OUSTER
namespace {

class PcapScanSource final : public scanio::ScanSource {
 public:
  PcapScanSource(const std::string& pcap, const std::string& metadata) {
    config_.input = ouster::OusterSourceConfig::Input::Pcap;
    config_.pcap = pcap;
    config_.metadata = metadata;
    // One pass: the sweep count, the IMU, and every error the capture holds.
    ouster::OusterSource src(config_);
    std::vector<Scan> scans;
    while (src.step(&scans, &imu_)) {
      count_ += scans.size();
      scans.clear();
    }
    count_ += scans.size();
    if (count_ == 0)
      throw std::runtime_error("pcap '" + pcap + "' holds no whole sweep on lidar port " +
                               std::to_string(ouster::lidar_port_of(config_, src.sensor())) +
                               " (is it a capture of that sensor?)");
    meta_.period = src.sensor().frame_period();
    meta_.bin_layout = scanio::BinLayout::Xyzit;
    const ouster::SweepStats& st = src.sweep_stats();
    summary_ = std::to_string(count_) + " sweeps of " + std::to_string(src.sensor().columns_per_frame) + "x" +
               std::to_string(src.sensor().rate_hz) + " " + ouster::to_string(src.sensor().profile) + " in pcap " +
               pcap + " (" + std::to_string(imu_.size()) + " IMU samples, " + std::to_string(st.missing_columns) +
               " columns missing, " + std::to_string(st.lost_sweeps) + " sweeps lost)";
  }
  size_t size() const override { return count_; }
  Scan read(size_t i) override {
    if (i >= count_) throw std::out_of_range(label(i) + " is beyond the capture's " + std::to_string(count_));
    if (!src_ || i < next_) {  // (re)start from the capture's beginning
      src_ = std::make_unique<ouster::OusterSource>(config_);
      queue_.clear();
      next_ = 0;
    }
    for (;;) {
      while (!queue_.empty() && next_ < i) {  // sweeps before i: decoded, not wanted
        queue_.pop_front();
        ++next_;
      }
      if (!queue_.empty()) break;  // its front is sweep i
      std::vector<Scan> scans;
      std::vector<ImuSample> imu;
      const bool more = src_->step(&scans, &imu);
      for (Scan& s : scans) queue_.push_back(std::move(s));
      if (!more && queue_.empty())
        throw std::runtime_error(label(i) + ": the capture ended early (it changed since it was opened?)");
    }
    Scan s = std::move(queue_.front());
    queue_.pop_front();
    ++next_;
    s.seq = i;
    return s;
  }
  std::string label(size_t i) const override {
    return "pcap '" + config_.pcap + "', sweep " + std::to_string(i + 1);
  }
  std::string output_name(size_t) const override { return ""; }
  const scanio::SequenceMeta& meta() const override { return meta_; }
  scanio::ScanFormat format() const override { return scanio::ScanFormat::Pcd; }
  std::string describe() const override { return summary_; }
  const std::vector<ImuSample>& imu() const override { return imu_; }
  std::string imu_label(size_t i) const override {
    return "pcap '" + config_.pcap + "', IMU sample " + std::to_string(i + 1);
  }

 private:
  ouster::OusterSourceConfig config_;
  scanio::SequenceMeta meta_;
  size_t count_ = 0;
  std::vector<ImuSample> imu_;
  std::string summary_;
  std::unique_ptr<ouster::OusterSource> src_;
  std::deque<Scan> queue_;  ///< decoded, not yet read; front is sweep next_
  size_t next_ = 0;
};

}  // namespace

std::unique_ptr<scanio::ScanSource> open_pcap_scan_source(const std::string& pcap, const std::string& metadata) {
  return std::make_unique<PcapScanSource>(pcap, metadata);
}
#else
std::unique_ptr<scanio::ScanSource> open_pcap_scan_source(const std::string& pcap, const std::string&) {
  throw std::runtime_error("cannot read pcap '" + pcap +
                           "': this kestrel was built without the Ouster input (libpcap-dev was not found)");
}
#endif

}  // namespace kestrel::cli
