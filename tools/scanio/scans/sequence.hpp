#pragma once
// A scan sequence: a folder of scan files of one format, in name order, with
// optionally
//   times.txt      one stamp (s) per scan, the sweep's start (KITTI's convention)
//   sequence.json  {"format", "scan_period", "bin_layout", "lidar_extrinsic": [x y z qw qx qy qz]}
//   groundtruth.txt  base_link poses, TUM (kestrel export-sequence writes it)
// Without times.txt a scan's stamp comes from absolute point times in the
// file, else from its index times the scan period.
#include <optional>
#include <string>
#include <vector>

#include "scan_file.hpp"

namespace kestrel::scanio {

struct SequenceMeta {
  double period = 0.1;  ///< s, sweep duration
  BinLayout bin_layout = BinLayout::Xyzi;
  Iso3 lidar_extrinsic = Iso3::Identity();  ///< LiDAR in base_link
};

class ScanSequence {
 public:
  /// Lists DIR and reads its sequence.json and times.txt if present; `period`
  /// overrides the scan period. Throws std::runtime_error naming the folder or
  /// file: no scan files, several formats, a malformed sidecar, or a times.txt
  /// whose count differs from the number of files.
  explicit ScanSequence(const std::string& dir, std::optional<double> period = std::nullopt);

  size_t size() const { return files_.size(); }
  ScanFormat format() const { return format_; }
  const std::string& dir() const { return dir_; }
  const std::string& path(size_t i) const { return files_.at(i); }
  const SequenceMeta& meta() const { return meta_; }
  /// Reads scan i (seq = i).
  Scan read(size_t i) const;

 private:
  std::string dir_;
  ScanFormat format_ = ScanFormat::Pcd;
  SequenceMeta meta_;
  std::vector<std::string> files_;
  std::vector<double> times_;  ///< empty without times.txt
};

/// Writes a sequence folder scan by scan; times.txt grows with each scan.
class SequenceWriter {
 public:
  /// Creates DIR. Throws std::runtime_error if it cannot.
  SequenceWriter(const std::string& dir, ScanFormat format, const SequenceMeta& meta);
  /// Writes `name` (default: the 6-digit index and the format's extension)
  /// and returns its path.
  std::string write(const Scan& scan, const std::string& name = "");
  /// Writes times.txt and sequence.json; call after the last scan.
  void finish() const;
  size_t written() const { return stamps_.size(); }

 private:
  std::string dir_;
  ScanFormat format_;
  SequenceMeta meta_;
  std::vector<double> stamps_;
};

}  // namespace kestrel::scanio
