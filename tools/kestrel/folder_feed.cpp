// A scan sequence folder as a ScanFeed, and an IMU file put under any feed
// (see scan_feed.hpp).
#include <filesystem>

#include "imu_file.hpp"
#include "scan_feed.hpp"

namespace kestrel::cli {
namespace {

class FolderFeed final : public ScanFeed {
 public:
  FolderFeed(const std::string& dir, std::optional<double> period) : seq_(dir, period) {}
  bool next(Scan* scan, std::vector<ImuSample>* imu) override {
    imu->clear();
    if (i_ >= seq_.size()) return false;
    *scan = seq_.read(i_++);  // throws naming the file
    return true;
  }
  std::string where() const override { return "scan file '" + seq_.path(i_ - 1) + "'"; }
  std::string imu_where() const override { return "scan folder '" + seq_.dir() + "' (no IMU)"; }
  std::string file_name() const override { return std::filesystem::path(seq_.path(i_ - 1)).filename().string(); }
  size_t size_hint() const override { return seq_.size(); }
  const scanio::SequenceMeta& meta() const override { return seq_.meta(); }
  scanio::ScanFormat format() const override { return seq_.format(); }
  std::string describe() const override {
    return std::to_string(seq_.size()) + " ." + scanio::to_string(seq_.format()) + " scans in " + seq_.dir();
  }
  size_t imu_count() const override { return 0; }

 private:
  scanio::ScanSequence seq_;
  size_t i_ = 0;
};

// The inner feed's scans; its own IMU is dropped for the file's, handed
// over up to each scan's end. The file is small (tens of bytes a sample).
class ImuFileFeed final : public ScanFeed {
 public:
  ImuFileFeed(std::unique_ptr<ScanFeed> inner, const std::string& imu_file)
      : inner_(std::move(inner)), imu_file_(imu_file), imu_(scanio::read_imu_file(imu_file)) {}
  bool next(Scan* scan, std::vector<ImuSample>* imu) override {
    if (!inner_->next(scan, imu)) return false;
    imu->clear();
    for (; next_imu_ < imu_.size() && imu_[next_imu_].t <= scan->end_time(); ++next_imu_) imu->push_back(imu_[next_imu_]);
    return true;
  }
  std::string where() const override { return inner_->where(); }
  std::string imu_where() const override { return "IMU file '" + imu_file_ + "'"; }
  std::string file_name() const override { return inner_->file_name(); }
  size_t size_hint() const override { return inner_->size_hint(); }
  const scanio::SequenceMeta& meta() const override { return inner_->meta(); }
  scanio::ScanFormat format() const override { return inner_->format(); }
  std::string describe() const override { return inner_->describe(); }
  size_t imu_count() const override { return imu_.size(); }

 private:
  std::unique_ptr<ScanFeed> inner_;
  std::string imu_file_;
  std::vector<ImuSample> imu_;
  size_t next_imu_ = 0;
};

}  // namespace

std::unique_ptr<ScanFeed> open_folder_feed(const std::string& dir, std::optional<double> period) {
  return std::make_unique<FolderFeed>(dir, period);
}

std::unique_ptr<ScanFeed> with_imu_file(std::unique_ptr<ScanFeed> feed, const std::string& imu_file) {
  return std::make_unique<ImuFileFeed>(std::move(feed), imu_file);
}

}  // namespace kestrel::cli
