#include "scan_feed.hpp"

#include <filesystem>

#include "imu_file.hpp"

namespace kestrel::cli {
namespace {

class SequenceFeed final : public ScanFeed {
 public:
  SequenceFeed(const std::string& dir, std::optional<double> period, const std::string& imu_file)
      : seq_(dir, period), imu_file_(imu_file) {
    if (!imu_file.empty()) imu_ = scanio::read_imu_file(imu_file);
  }
  bool next(Scan* scan, std::vector<ImuSample>* imu) override {
    if (i_ >= seq_.size()) return false;
    *scan = seq_.read(i_++);
    imu->clear();
    for (; next_imu_ < imu_.size() && imu_[next_imu_].t <= scan->end_time(); ++next_imu_) imu->push_back(imu_[next_imu_]);
    return true;
  }
  std::string where() const override { return "scan file '" + label() + "'"; }
  std::string label() const override { return seq_.path(i_ - 1); }
  std::string imu_where() const override { return "IMU file '" + imu_file_ + "'"; }
  std::string file_name() const override { return std::filesystem::path(seq_.path(i_ - 1)).filename().string(); }
  size_t size_hint() const override { return seq_.size(); }
  const scanio::SequenceMeta& meta() const override { return seq_.meta(); }
  scanio::ScanFormat format() const override { return seq_.format(); }
  std::string describe() const override {
    return std::to_string(seq_.size()) + " ." + scanio::to_string(seq_.format()) + " scans in " + seq_.dir();
  }
  size_t imu_count() const override { return imu_.size(); }

 private:
  scanio::ScanSequence seq_;
  std::string imu_file_;
  std::vector<ImuSample> imu_;
  size_t i_ = 0, next_imu_ = 0;
};

}  // namespace

std::unique_ptr<ScanFeed> open_sequence_feed(const std::string& dir, std::optional<double> period,
                                             const std::string& imu_file) {
  return std::make_unique<SequenceFeed>(dir, period, imu_file);
}

}  // namespace kestrel::cli
