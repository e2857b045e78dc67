#pragma once
// Where an offline command (kestrel odometry, map, export-sequence) takes
// its scans and IMU from: a folder of scan files (ScanSequence), a sensor's
// capture (--pcap, tools/kestrel/pcap_scan_source.cpp) or a recording. Each
// yields its sweeps in time order with per-point times, and the IMU samples
// it holds on the same clock.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sequence.hpp"

namespace kestrel::scanio {

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual size_t size() const = 0;
  /// Scan i (seq = i). Reading in order is cheap; a capture re-reads from its
  /// start to go back. Throws std::runtime_error naming the source and scan.
  virtual Scan read(size_t i) = 0;
  /// What a message about scan i names: "scan file 'F'", "pcap 'F', sweep N".
  virtual std::string label(size_t i) const = 0;
  /// The file name scan i keeps in an output sequence; empty: the writer's
  /// numbering.
  virtual std::string output_name(size_t i) const = 0;
  virtual const SequenceMeta& meta() const = 0;
  /// The format an output sequence of this source is written in by default.
  virtual ScanFormat format() const = 0;
  /// One line for the progress log: "1200 .pcd scans in DIR".
  virtual std::string describe() const = 0;
  /// IMU samples on the scans' clock, base_link; empty if the source has none.
  virtual const std::vector<ImuSample>& imu() const = 0;
  /// What a message about IMU sample i names.
  virtual std::string imu_label(size_t i) const = 0;
};

/// A folder of scan files (ScanSequence) as a ScanSource; it holds no IMU.
class FolderScanSource final : public ScanSource {
 public:
  explicit FolderScanSource(const std::string& dir, std::optional<double> period = std::nullopt) : seq_(dir, period) {}
  size_t size() const override { return seq_.size(); }
  Scan read(size_t i) override { return seq_.read(i); }
  std::string label(size_t i) const override { return "scan file '" + seq_.path(i) + "'"; }
  std::string output_name(size_t i) const override;
  const SequenceMeta& meta() const override { return seq_.meta(); }
  ScanFormat format() const override { return seq_.format(); }
  std::string describe() const override;
  const std::vector<ImuSample>& imu() const override { return imu_; }
  std::string imu_label(size_t i) const override { return "IMU sample " + std::to_string(i + 1); }
  const ScanSequence& sequence() const { return seq_; }

 private:
  ScanSequence seq_;
  std::vector<ImuSample> imu_;
};

}  // namespace kestrel::scanio
