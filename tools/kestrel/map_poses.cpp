#include "map_poses.hpp"

#include <cstdio>
#include <stdexcept>

#include "kitti_io.hpp"

namespace kestrel::cli {

namespace {
std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6f", t);
  return buf;
}

std::vector<Pose> interpolated(const std::string& file, const std::vector<StampedPose>& track, const ScanTimes& scans) {
  std::vector<Pose> out;
  out.reserve(scans.end.size());
  for (size_t i = 0; i < scans.end.size(); ++i) {
    const std::optional<Pose> p = odom::interpolate_pose(track, scans.end[i]);
    if (!p)
      throw std::invalid_argument("pose file '" + file + "' covers [" + seconds(track.front().t) + ", " +
                                  seconds(track.back().t) + "] s but " + scans.files[i] + " ends at " +
                                  seconds(scans.end[i]) + " s: the time stamps do not cover the scans");
    out.push_back(*p);
  }
  return out;
}
}  // namespace

std::vector<Pose> poses_for_scans(const std::string& pose_file, const ScanTimes& scans, odom::PoseFormat* format) {
  const odom::PoseFormat f = odom::detect_pose_format(pose_file);
  if (format) *format = f;
  if (f == odom::PoseFormat::Tum) return interpolated(pose_file, odom::read_pose_track(pose_file).poses, scans);
  std::vector<Pose> rows = odom::read_kitti(pose_file);
  if (rows.size() != scans.end.size())
    throw std::invalid_argument("KITTI pose file '" + pose_file + "' has " + std::to_string(rows.size()) +
                                " poses but the sequence has " + std::to_string(scans.end.size()) +
                                " scans: mismatched counts (KITTI rows pair with scans by row)");
  return rows;
}

RegisteredScan register_scan(const Scan& scan, const Pose& T_map_base, const Iso3& T_base_lidar) {
  // The same arithmetic as the flight loop (double pose, float points), so
  // that a flight's scans and poses give the flight's map bit for bit.
  const Iso3 T_map_lidar = T_map_base.iso() * T_base_lidar;
  RegisteredScan rs;
  rs.t = scan.end_time();
  rs.origin = T_map_lidar.translation();
  const Eigen::Matrix3f R = T_map_lidar.rotation().cast<float>();
  const Eigen::Vector3f tr = T_map_lidar.translation().cast<float>();
  rs.points.reserve(scan.points.size());
  for (const LidarPoint& lp : scan.points) rs.points.push_back(R * Vec3f(lp.x, lp.y, lp.z) + tr);
  return rs;
}

}  // namespace kestrel::cli
