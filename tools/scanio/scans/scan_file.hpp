#pragma once
// One LiDAR sweep as a file: PCD (Kestrel's reader), PLY (through PCL) or KITTI-style
// float32 .bin. Per-point time comes from a field `t`, `time` or
// `timestamp` (an integer field counts nanoseconds, a floating one seconds;
// values that look absolute, above 1e3 s, are taken relative to the sweep's
// stamp). Without such a field each point's time follows its azimuth over
// the scan period (counter-clockwise from the first point, as the simulated
// sensor spins).
#include <optional>
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::scanio {

enum class ScanFormat { Pcd, Ply, Bin };
/// "pcd", "ply" or "bin"; throws std::invalid_argument otherwise.
ScanFormat parse_format(const std::string& name);
const char* to_string(ScanFormat f);  ///< "pcd", "ply", "bin"
/// The format a file name's extension names, if any.
std::optional<ScanFormat> format_of_path(const std::string& path);

/// .bin layouts: KITTI's 4 float32 per point (x y z intensity), or the same
/// with a 5th float32, the point's time in seconds since the stamp.
enum class BinLayout { Xyzi, Xyzit };
BinLayout parse_bin_layout(const std::string& name);  ///< "xyzi" or "xyzit"
const char* to_string(BinLayout l);

/// Points as a file holds them, before their times are made relative.
struct CloudFile {
  std::vector<LidarPoint> points;  ///< LidarPoint::time unset
  std::vector<double> time;        ///< per point, seconds as stored; empty without a time field
  std::string time_field;          ///< the field it came from
};

/// How a sequence's files are read (see sequence.hpp for where the values come from).
struct ReadOptions {
  double period = 0.1;                  ///< s, sweep duration
  BinLayout bin_layout = BinLayout::Xyzi;
  /// Without a time field: each point timed by its azimuth (a raw sweep of a
  /// spinning sensor), or false: all at the stamp (a cloud taken at one
  /// instant or already deskewed, a submap).
  bool azimuth_times = true;
};

/// Reads one file into a Scan with times relative to its stamp. `stamp` (for
/// example from times.txt) wins over absolute point times; with neither the
/// stamp is `default_stamp`. Non-finite points (an organised cloud's missing
/// returns) are dropped. Throws std::runtime_error naming the file and what is wrong.
Scan read_scan(const std::string& path, const ReadOptions& opt, std::optional<double> stamp = std::nullopt,
               uint64_t seq = 0, double default_stamp = 0.0);

/// Writes x, y, z, intensity, time (s since the stamp), ring; PCD and PLY
/// binary. The format follows the extension. Throws std::runtime_error naming the file.
void write_scan(const std::string& path, const Scan& scan, BinLayout bin_layout = BinLayout::Xyzi);

/// Writes bare points (a map's occupied voxel centres) with fields x, y, z,
/// float32, as binary PCD or PLY by the extension. Throws std::runtime_error
/// naming the file for another extension or a failed write.
void write_points(const std::string& path, const std::vector<Vec3f>& points);

// The format back ends (one translation unit each; PCL only in pcl_formats.cpp,
// which writes PCD and PLY and reads PLY).
CloudFile read_pcd_cloud(const std::string& path);
CloudFile read_ply_cloud(const std::string& path);
void write_pcl_cloud(const std::string& path, const Scan& scan, ScanFormat format);
void write_pcl_points(const std::string& path, const std::vector<Vec3f>& points, ScanFormat format);
CloudFile read_bin_cloud(const std::string& path, BinLayout layout);
void write_bin_cloud(const std::string& path, const Scan& scan, BinLayout layout);

}  // namespace kestrel::scanio
