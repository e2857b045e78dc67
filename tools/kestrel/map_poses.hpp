#pragma once
// Where each scan of a sequence was taken, for `kestrel map`: from a pose
// file (base_link in map), checked against the scans before any is mapped.
#include <string>
#include <vector>

#include "kestrel/types.hpp"
#include "pose_file.hpp"

namespace kestrel::cli {

/// What the pose file is checked against: each scan's file and the time its
/// pose refers to (the sweep's end, as odometry estimates and
/// export-sequence's groundtruth.txt do).
struct ScanTimes {
  std::vector<std::string> files;  ///< what a message names each scan by (ScanSource::label)
  std::vector<double> end;
};

/// One base_link pose per scan. TUM poses are interpolated at each scan's end
/// (linear in position, slerp in orientation; a pose stamped within 1 us of it
/// is used as is); KITTI rows (no stamps) pair with the scans by row. Throws
/// std::invalid_argument naming the file: unreadable or malformed, stamps that
/// do not cover a scan (naming the first such scan), or for KITTI a row count
/// other than the scan count (mismatched counts).
std::vector<Pose> poses_for_scans(const std::string& pose_file, const ScanTimes& scans,
                                  odom::PoseFormat* format = nullptr);

/// T_map_lidar applied to a sweep's points, as the flight loop registers a
/// scan for the mapping slot (float points, the sensor origin in map).
RegisteredScan register_scan(const Scan& scan, const Pose& T_map_base, const Iso3& T_base_lidar);

}  // namespace kestrel::cli
