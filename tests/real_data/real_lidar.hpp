#pragma once
// What the real-data tests share: where ../shared/real-lidar is, reading its
// clouds and poses, registering a pair with a plugin as `kestrel register`
// does, and pose errors. The data is licensed for non-commercial use only:
// it is read from beside the repository, never copied into it, and a test
// skips with a message where it is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "kestrel/loader.hpp"
#include "scan_file.hpp"
#include "scan_pair.hpp"

namespace kestrel::real_data {

/// ../shared/real-lidar beside the repository root, or "" if absent.
inline std::string data_dir() {
  const std::filesystem::path p = std::filesystem::path(KESTREL_SOURCE_DIR) / ".." / "shared" / "real-lidar";
  return std::filesystem::is_directory(p) ? std::filesystem::canonical(p).string() : std::string();
}

#define KESTREL_REQUIRE_REAL_DATA(dir)                                                                \
  const std::string dir = ::kestrel::real_data::data_dir();                                         \
  if (dir.empty())                                                                                   \
    GTEST_SKIP() << "real LiDAR data not found at ../shared/real-lidar beside the repository "       \
                    "(licensed for non-commercial use, not shipped with Kestrel): test skipped";

/// A cloud as `kestrel register` reads it: without a time field, all points at the stamp.
inline Scan read_cloud(const std::string& path) {
  scanio::ReadOptions opt;
  opt.azimuth_times = false;
  return scanio::read_scan(path, opt);
}

/// poses.txt of the KITTI submaps: index x y z qx qy qz qw, T_world_submap.
inline std::vector<Iso3> read_poses(const std::string& path) {
  std::ifstream in(path);
  std::vector<Iso3> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double i, x, y, z, qx, qy, qz, qw;
    if (!(is >> i >> x >> y >> z >> qx >> qy >> qz >> qw)) continue;
    Iso3 T = Iso3::Identity();
    T.linear() = Quat(qw, qx, qy, qz).normalized().toRotationMatrix();
    T.translation() = Vec3(x, y, z);
    out.push_back(T);
  }
  return out;
}

inline Iso3 make_pose(const Vec3& t, const Vec3& axis, double angle) {
  Iso3 T = Iso3::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

struct PoseError {
  double position = 0.0;  ///< m
  double rotation = 0.0;  ///< rad
};
inline PoseError error_of(const Iso3& estimate, const Iso3& truth) {
  const Iso3 d = truth.inverse() * estimate;
  return {d.translation().norm(), Eigen::AngleAxisd(d.rotation()).angle()};
}

/// Normalised estimation error squared of a registration: the error
/// [position; rotation] (both in the target frame, the rotation about the
/// source sensor) weighed by the reported covariance; 6 on average when the
/// covariance is honest.
inline double nees(const cli::ScanPairResult& r, const Iso3& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = r.T_target_source.translation() - truth.translation();
  const Eigen::AngleAxisd d(r.T_target_source.rotation() * truth.rotation().transpose());
  e.tail<3>() = d.angle() * d.axis();
  return e.dot(r.covariance.ldlt().solve(e));
}

/// A plugin's defaults, registered as `kestrel register` does.
inline cli::ScanPairResult register_with(const std::string& plugin, const Scan& target, const Scan& source,
                                         const Iso3& initial, bool want_points = false) {
  static PluginRegistry registry;
  const PluginInfo& info = registry.find("odometry", plugin);
  return cli::register_scan_pair(registry, plugin, Params::defaults(*info.schema), target, source, initial,
                                 want_points);
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace kestrel::real_data
