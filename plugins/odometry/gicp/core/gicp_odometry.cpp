#include "gicp_odometry.hpp"

#include <cmath>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>

#include "base_covariance.hpp"
#include "constant_velocity.hpp"
#include "degeneracy.hpp"
#include "scan_checks.hpp"
#include "scan_matcher.hpp"

namespace kestrel::gicp {

struct GicpOdometry::Impl {
  GicpConfig cfg;
  Iso3 T_base_lidar;
  ScanMatcher matcher;
  std::optional<double> last_stamp;
  std::optional<ImuSample> imu;
  // LiDAR end poses of the last two scans, for the constant-velocity model.
  std::deque<std::pair<double, Iso3>> history;
  std::deque<std::vector<Vec3f>> keyframes;  // voxel filtered, in the map
  Iso3 last_keyframe = Iso3::Identity();
  Iso3 T_start_map = Iso3::Identity();  // inverse of the first base pose in the gravity-aligned map

  Impl(const GicpConfig& c, const Iso3& e) : cfg(c), T_base_lidar(e), matcher(c) {}

  void rebuild_target() {
    std::vector<Vec3f> all;
    for (const auto& k : keyframes) all.insert(all.end(), k.begin(), k.end());
    matcher.set_target(all);  // target covariances are recomputed once, then reused
  }
};

GicpOdometry::GicpOdometry(const GicpConfig& cfg, const Iso3& T_base_lidar)
    : impl_(new Impl(cfg, T_base_lidar)) {}  // the matcher validates cfg

GicpOdometry::~GicpOdometry() = default;

void GicpOdometry::add_imu(const ImuSample& imu) {
  if (!std::isfinite(imu.t)) throw std::invalid_argument("gicp odometry: IMU sample with a non-finite time");
  if (!imu.has_orientation) return;  // a bare IMU: no attitude to level the map frame with
  if (!all_finite(imu.orientation)) throw std::invalid_argument("gicp odometry: IMU sample with a non-finite orientation");
  impl_->imu = imu;
}

OdometryEstimate GicpOdometry::process(const Scan& scan) {
  Impl& m = *impl_;
  odom::check_scan(scan, m.last_stamp);
  m.last_stamp = scan.stamp;
  const double t_end = scan.end_time();

  // The motion of the last two end poses, continued: deskew and prediction.
  ConstantVelocity motion = ConstantVelocity::still(t_end, Iso3::Identity());
  if (m.history.empty()) {
    Iso3 T_map_base = Iso3::Identity();
    if (m.imu) T_map_base.linear() = m.imu->orientation.normalized().toRotationMatrix();
    motion = ConstantVelocity::still(t_end, T_map_base * m.T_base_lidar);
    m.T_start_map = T_map_base.inverse();
  } else if (m.history.size() == 1) {
    motion = ConstantVelocity::still(m.history[0].first, m.history[0].second);
  } else {
    motion = ConstantVelocity::through(m.history[0].first, m.history[0].second, m.history[1].first,
                                       m.history[1].second);
  }
  const Iso3 predicted = motion.at(t_end);
  std::vector<Vec3f> cloud = motion.deskew(scan, t_end);

  OdometryEstimate est;
  est.t = t_end;
  Iso3 T = predicted;
  if (m.matcher.has_target()) {
    Fitness fit;
    for (int pass = 0; pass < m.cfg.deskew_passes; ++pass) {
      std::vector<Vec3f> candidate;
      if (pass > 0) {
        // The previous sweeps' motion deskewed this one, and a sweep's own
        // motion differs from it wherever the MAV accelerates or turns
        // harder. The alignment has just found where this sweep ends: the
        // motion from the previous end to it is this sweep's own, as far as
        // a constant velocity can say. Deskew with that, align again from
        // the pose found (a sweep's distortion and its pose depend on each
        // other; a fixed small number of passes settles them).
        motion = ConstantVelocity::through(m.history.back().first, m.history.back().second, t_end, T);
        candidate = motion.deskew(scan, t_end);
      }
      const MatchResult r = m.matcher.align(pass > 0 ? candidate : cloud, T);
      if (!r.accepted()) {
        if (pass == 0) {
          // A prediction measures nothing: no information (fit stays empty).
          est.degenerate = true;
          est.note = "GICP rejected: " + r.failure + "; pose predicted at constant velocity, no information; ";
        } else {
          est.note = "re-deskew pass " + std::to_string(pass + 1) + " rejected (" + r.failure + "), pass " +
                     std::to_string(pass) + " kept; ";
        }
        break;
      }
      T = r.T;
      fit = r.fitness;
      if (pass > 0) cloud = std::move(candidate);
    }
    if (!est.degenerate) {
      const odom::DegeneracyReport d = odom::check_degeneracy(fit.information, m.cfg.degeneracy_ratio);
      est.degenerate = d.degenerate;
      est.note += d.note;
    }
    Mat6 Rs = Mat6::Zero();
    Rs.block<3, 3>(0, 0) = Rs.block<3, 3>(3, 3) = m.T_start_map.rotation();
    est.covariance = Rs * base_covariance(fit.information, T, m.T_base_lidar) * Rs.transpose();
  } else {
    est.note = "first scan: map frame initialised";
  }
  est.pose = Pose::from_iso(m.T_start_map * T * m.T_base_lidar.inverse());

  m.history.emplace_back(t_end, T);
  while (m.history.size() > 2) m.history.pop_front();
  deskewed_.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) deskewed_[i] = (m.T_base_lidar * cloud[i].cast<double>()).cast<float>();

  const double moved = (T.translation() - m.last_keyframe.translation()).norm();
  const double turned = Eigen::AngleAxisd(m.last_keyframe.rotation().transpose() * T.rotation()).angle();
  if (!m.matcher.has_target() || moved > m.cfg.keyframe_distance || turned > m.cfg.keyframe_angle) {
    std::vector<Vec3f> kf = voxel_filter(cloud, m.cfg.map_voxel);
    const Eigen::Isometry3f Tf = T.cast<float>();
    for (Vec3f& p : kf) p = Tf * p;
    m.keyframes.push_back(std::move(kf));
    while (static_cast<int>(m.keyframes.size()) > m.cfg.max_keyframes) m.keyframes.pop_front();
    m.rebuild_target();
    m.last_keyframe = T;
    ++keyframes_added_;
  }
  return est;
}

}  // namespace kestrel::gicp
