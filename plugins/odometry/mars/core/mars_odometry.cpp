#include "mars_odometry.hpp"

#include <sstream>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "degeneracy.hpp"
#include "scan_checks.hpp"

namespace kestrel::mars {

MarsOdometry::MarsOdometry(const MarsConfig& cfg, const Iso3& T_base_lidar)
    : cfg_(cfg),
      T_base_lidar_(T_base_lidar),
      pool_((cfg.validate(), cfg.workers)),
      builder_(cfg.grid),
      map_(cfg.grid, cfg.max_keyframes, cfg.min_surfel_points),
      stream_(builder_, cfg.segments, cfg.min_surfel_points, cfg.stream_nice) {}

void MarsOdometry::add_imu(const ImuSample& imu) {
  if (!std::isfinite(imu.t) || !imu.angular_velocity.allFinite() || !imu.specific_force.allFinite() ||
      (imu.has_orientation && !all_finite(imu.orientation)))
    throw std::invalid_argument("mars odometry: IMU sample with a non-finite time, rate, force or orientation");
  if (!imu_.empty() && imu.t < imu_.back().t) imu_.clear();  // time went back: start over
  imu_.push_back(imu);
  // A sweep lasts 0.1 s: one second of samples is plenty, and bounded.
  while (imu_.size() > 1 && imu_.back().t - imu_.front().t > 1.0) imu_.pop_front();
}

std::vector<TiltObservation> MarsOdometry::tilt_during(const Scan& scan) const {
  std::vector<TiltObservation> out;
  if (!gravity_aligned_ || cfg_.imu_tilt_std <= 0.0) return out;
  // Every sample inside the sweep (the spline is only valid up to its end):
  // one instant alone would let the spline bend there and nowhere else.
  for (const ImuSample& s : imu_) {
    if (!s.has_orientation || s.t < scan.stamp || s.t > scan.end_time()) continue;
    TiltObservation o;
    o.time = s.t;
    const Eigen::Matrix3d R_map_lidar = s.orientation.normalized().toRotationMatrix() * T_base_lidar_.rotation();
    o.up_lidar = R_map_lidar.transpose() * Eigen::Vector3d::UnitZ();
    // As strong as the source says its attitude is.
    o.inv_std = 1.0 / (s.orientation_std > 0.0 ? s.orientation_std : cfg_.imu_tilt_std);
    out.push_back(o);
  }
  for (TiltObservation& o : out) o.weight = 1.0 / std::sqrt(static_cast<double>(out.size()));
  return out;
}

std::optional<Eigen::Matrix3d> MarsOdometry::initial_attitude() const {
  // The flight controller's attitude, where there is one ...
  for (auto it = imu_.rbegin(); it != imu_.rend(); ++it)
    if (it->has_orientation) return it->orientation.normalized().toRotationMatrix();
  // ... else roll and pitch from the accelerometer (at rest it reads +g up),
  // averaged over the last 0.2 s; yaw is arbitrary and set to zero.
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = imu_.rbegin(); it != imu_.rend() && imu_.back().t - it->t <= 0.2; ++it, ++n) f += it->specific_force;
  if (n == 0 || !(f.norm() > 1e-6)) return std::nullopt;
  const Eigen::Vector3d up_body = f.normalized();
  // The rotation taking the body's measured up onto the map's +z, without yaw.
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(up_body, Eigen::Vector3d::UnitZ());
  return q.toRotationMatrix();
}

void MarsOdometry::predict_rotation(double t_from) {
  // The gyro's rotation from t_from (the last registered instant) to the
  // time of each control point past it replaces the constant-rate
  // extrapolation: a hard yaw or a jolt between sweeps is then no
  // prediction error at all. That includes the control points the last
  // sweep ended on: their knots lie past its data, which barely held them.
  if (!cfg_.imu_rotation_prediction) return;
  if (imu_.empty() || imu_.front().t > t_from || imu_.back().t <= t_from) return;
  const Eigen::Matrix3d R_bl = T_base_lidar_.rotation();
  const Eigen::Quaterniond q_from = spline_.sample(t_from).q.normalized();
  // One pass in time order: `whole` is the body's rotation from t_from to
  // the start of the sample interval under way (each sample's rate held
  // until the next sample; the last one's beyond the data, as the spline's
  // last control point carries a knot past the sweep's end), and each
  // control point adds the part of that interval up to its own knot.
  size_t k = 0;
  while (k + 1 < imu_.size() && imu_[k + 1].t <= t_from) ++k;  // the sample whose rate holds at t_from
  Eigen::Quaterniond whole = Eigen::Quaterniond::Identity();
  double since = t_from;
  for (long j = spline_.first_index(); j < spline_.end_index(); ++j) {
    // Control point j of a uniform cubic B-spline carries knot j - 1.
    const double tj = spline_.t0() + spline_.dt() * static_cast<double>(j - 1);
    if (tj <= t_from + 1e-9) continue;
    for (; k + 1 < imu_.size() && imu_[k + 1].t <= tj; ++k) {
      whole = whole * so3_exp<double>(Eigen::Vector3d(imu_[k].angular_velocity * (imu_[k + 1].t - since)));
      since = imu_[k + 1].t;
    }
    const Eigen::Quaterniond dq = whole * so3_exp<double>(Eigen::Vector3d(imu_[k].angular_velocity * (tj - since)));
    const Eigen::Quaterniond dq_lidar(R_bl.transpose() * dq.toRotationMatrix() * R_bl);
    spline_.at(j).q = (q_from * dq_lidar).normalized();
  }
}

OdometryEstimate MarsOdometry::process(const Scan& raw) {
  finish_map_update();  // the checks, the surfel builder and the registration share the pool with it
  SweepStream::Taken streamed = stream_.take(raw);  // what was done while the sweep was fired
  // Returns no registration should use (input_filter.hpp). The streamed
  // surfels were built from all of them, so they are built anew then.
  Scan kept;
  const bool dropped = odom::filter_scan(raw, cfg_.input, T_base_lidar_, &kept, &filtered_);
  if (dropped) streamed = SweepStream::Taken{};
  const Scan& scan = dropped ? kept : raw;
  odom::check_scan(scan, last_stamp_, &pool_, streamed.checked);
  last_stamp_ = scan.stamp;

  WindowScan ws;
  ws.stamp = scan.stamp;
  ws.period = scan.period;
  ws.surfels = builder_.build(scan, cfg_.segments, cfg_.min_surfel_points, &pool_, &streamed.segments);
  index_segments(&ws, cfg_.segments);

  OdometryEstimate est;
  est.t = scan.end_time();
  if (spline_.size() == 0) {
    // First sweep: the map frame starts at base_link, gravity aligned by the IMU's attitude.
    Iso3 T_map_base = Iso3::Identity();
    if (const std::optional<Eigen::Matrix3d> R = initial_attitude()) {
      T_map_base.linear() = *R;
      gravity_aligned_ = true;
    }
    const Iso3 T0 = T_map_base * T_base_lidar_;
    spline_ = UniformSpline::held_at(scan.stamp, cfg_.knot_spacing, Quat(T0.rotation()), T0.translation(),
                                     scan.end_time());
    window_.push_back(std::move(ws));
    last_keyframe_ = T0;
    keep_sweep(raw, T0);
    maybe_keyframe(scan, T0);
    T_start_map_ = T_map_base.inverse();
    est.pose = Pose();  // identity: the estimate is relative to the start
    est.note = "first scan: map frame initialised";
    return est;
  }

  const double registered_until = spline_.t_max();  // the previous sweep's end
  spline_.extend_to(scan.end_time());
  predict_rotation(registered_until);
  ws.tilt = tilt_during(scan);
  window_.push_back(std::move(ws));
  while (static_cast<int>(window_.size()) > cfg_.window_scans) window_.pop_front();
  // Control points that also shape the trajectory before the window stay fixed.
  double u;
  long first_free = spline_.locate(window_.front().stamp, &u) + 3;
  const SplineSample<double> predicted = spline_.sample(scan.end_time());
  // A prediction outside the rounds' basin is found by the coarse alignment.
  last_coarse_ = coarse_align(spline_, window_.back(), map_, cfg_, false, &pool_);
  coarse_checks_ += last_coarse_.full ? 1 : 0;
  if (last_coarse_.moved > 0.0 || last_coarse_.turned > 0.0) {
    // It acts only on errors of decimetres or degrees within one sweep,
    // far beyond what the motion prior lets the trajectory do between two
    // (tens of m/s^2): a stretch of dropped sweeps, a bump, a recording that
    // starts in motion or jumps. The trajectory cannot bend that far and
    // still be smooth, so it starts afresh at this sweep, at the corrected
    // pose, every control point free; the map stays.
    restart_at(scan, last_coarse_.correction * to_iso(predicted));
    first_free = spline_.first_index();
    ++coarse_corrections_;
  }
  std::vector<WindowScan*> win;
  for (auto& w : window_) win.push_back(&w);
  // A restarted trajectory has nothing to lean on yet: its rounds run until
  // they settle, as a pair registration's do.
  MarsConfig round_cfg = cfg_;
  if (first_free == spline_.first_index()) round_cfg.iterations = std::max(cfg_.iterations, 10);
  // Both from the last sweep's registration, before it is replaced.
  const AxisPrior prior = axis_prior(predicted, scan.end_time());
  last_reg_ = register_window(&spline_, win, map_, round_cfg, first_free, &pool_, weak_axes(last_reg_, prior), prior);
  spline_.drop_before(window_.front().stamp);

  const Iso3 T_map_lidar_held = to_iso(spline_.sample(scan.end_time()));
  // The map and the trajectory stay where the solve held them; only the
  // reported pose moves to where the sweep places it along the held axis.
  Iso3 T_map_lidar = T_map_lidar_held;
  std::string held_note;
  T_map_lidar.translation() += held_axis_step(prior, &held_note);
  last_prediction_error_ = {(T_map_lidar_held.translation() - predicted.p).norm(),
                            Eigen::AngleAxisd(predicted.q.normalized().toRotationMatrix().transpose() *
                                              T_map_lidar.rotation())
                                .angle()};
  est.pose = Pose::from_iso(T_start_map_ * T_map_lidar * T_base_lidar_.inverse());
  fill_covariance(last_reg_.information, T_map_lidar, &est);
  // The reported information is the scans' alone, as it is where the motion
  // prior carries the pose. Along a held direction the estimator's
  // prediction outweighs the constant-velocity one, and the reported
  // position there is where the sweep's pairs put it (held_axis_step), so
  // the pair of them is the scans' measurement, not the estimator's echo.
  if (last_reg_.axis_prior_applied) est.note += "held to the estimator's prediction along the unlocalizable direction; ";
  est.note += held_note;
  keep_sweep(raw, T_map_lidar_held);
  maybe_keyframe(scan, T_map_lidar_held);
  return est;
}

Vec3 MarsOdometry::held_axis_step(const AxisPrior& prior, std::string* note) const {
  Vec3 step = Vec3::Zero();
  if (!cfg_.held_axis_from_scans || !last_reg_.axis_prior_applied) return step;
  // Held at sigma 0.01 m, the solution along the axis is the estimator's
  // prediction whatever the scans say; a step of the sweep's pairs alone
  // from there recovers what they say (they are near linear along the axis
  // within their basin), and their information, reported with it, is what
  // it is worth: the estimator weighs the two, as for any other direction.
  const Mat3 cov = odom::covariance_from_information(last_reg_.information).topLeftCorner<3, 3>();
  for (const Vec3& d : prior.axes) {
    const double sd = std::sqrt(std::max(d.dot(cov * d), 0.0));
    const double along = d.dot(last_reg_.scan_step.head<3>());
    if (!(sd <= cfg_.held_axis_max_step) || !std::isfinite(along)) continue;
    const double taken = std::clamp(along, -cfg_.held_axis_max_step, cfg_.held_axis_max_step);
    step += taken * d;
    std::ostringstream os;
    os.precision(2);
    os << "the sweep places it " << taken << " m from the held position (sd " << sd << " m); ";
    *note += os.str();
  }
  return step;
}

double MarsOdometry::localizability_sigma(const RegistrationResult& r, int i) const {
  // The strong terms' information along the direction, counted as the
  // reported covariance counts it (residual_correlation residuals a measurement).
  return std::sqrt(cfg_.residual_correlation / std::max(r.localizability[i], 1e-300));
}

WeakAxes MarsOdometry::unlocalizable(const RegistrationResult& r) const {
  WeakAxes weak;
  const double strongest = r.localizability.maxCoeff();
  for (int i = 0; i < 3; ++i)
    if (!(r.localizability[i] >= cfg_.degeneracy_ratio * strongest)) weak.axes.push_back(r.localizability_directions.col(i));
  return weak;
}

Mat3 MarsOdometry::weak_translation(const RegistrationResult& r) const {
  Mat3 P = Mat3::Zero();
  for (const Vec3& d : unlocalizable(r).axes) P += d * d.transpose();
  return P;
}

WeakAxes MarsOdometry::weak_axes(const RegistrationResult& r, const AxisPrior& prior) const {
  // Held to the estimator, an axis takes from the scans only what constrains
  // it strongly, too; without the prior (a stale state) the weak pairs stay,
  // or the motion prior alone would carry it.
  if (!(cfg_.drop_weak_terms || prior.active()) || r.associations == 0) return {};
  return unlocalizable(r);
}

void MarsOdometry::set_state_prior(const VehicleState& state) {
  if (state.valid && state.position.allFinite() && state.velocity.allFinite()) prior_ = state;
}

AxisPrior MarsOdometry::axis_prior(const SplineSample<double>& predicted, double t_end) const {
  AxisPrior out;
  if (!cfg_.degenerate_prior || !prior_ || last_reg_.associations == 0) return out;
  // A state from long before the sweep (a stalled estimator, a recording's
  // gap) is no prediction of where it ended.
  if (!(std::abs(t_end - prior_->t) <= kMaxStateAge)) return out;
  out.axes = unlocalizable(last_reg_).axes;
  if (out.axes.empty()) return out;
  // The estimator's base_link at the sweep's end (its state carried on at
  // its velocity for the few ms between), then the LiDAR there, in the
  // internal map; the lever arm turned by the predicted attitude.
  const Vec3 p_start = prior_->position + prior_->velocity * (t_end - prior_->t);
  const Mat3 R_map_base = predicted.q.normalized().toRotationMatrix() * T_base_lidar_.rotation().transpose();
  out.position = T_start_map_.inverse() * p_start + R_map_base * T_base_lidar_.translation();
  out.time = t_end;
  out.inv_std = 1.0 / cfg_.degenerate_prior_sigma;
  return out;
}

void MarsOdometry::restart_at(const Scan& scan, const Iso3& T_map_lidar) {
  WindowScan newest = std::move(window_.back());
  window_.clear();
  window_.push_back(std::move(newest));
  spline_ = UniformSpline::held_at(scan.stamp, cfg_.knot_spacing, Quat(T_map_lidar.rotation()),
                                   T_map_lidar.translation(), scan.end_time());
}

void MarsOdometry::fill_covariance(const Mat6& info, const Iso3& T_map_lidar, OdometryEstimate* est) const {
  const odom::DegeneracyReport d = odom::check_degeneracy(info, cfg_.degeneracy_ratio);
  est->degenerate = d.degenerate;
  est->note = d.note;
  const Mat3 weak = weak_translation(last_reg_);
  if (!weak.isZero()) {
    // The eigenvalues can miss it: many weak terms add up (localizability).
    const Eigen::Index i = [&] { Eigen::Index k; last_reg_.localizability.minCoeff(&k); return k; }();
    const Vec3 dir = last_reg_.localizability_directions.col(i);
    std::ostringstream os;
    os.precision(2);
    os << "translation localizability along (" << dir.x() << ", " << dir.y() << ", " << dir.z() << ") "
       << last_reg_.localizability[i] / std::max(last_reg_.localizability.maxCoeff(), 1e-300) << " of the strongest, sd "
       << localizability_sigma(last_reg_, static_cast<int>(i)) << " m; ";
    est->degenerate = true;
    est->note += os.str();
  }
  if (last_reg_.associations < 50) {
    est->degenerate = true;
    est->note += "only " + std::to_string(last_reg_.associations) + " surfel associations; ";
  }
  // Covariance of the LiDAR pose (left perturbation about the sensor), moved to base_link.
  const Mat6 cov_lidar = odom::covariance_from_information(info);
  const Eigen::Vector3d lever = T_map_lidar.rotation() * T_base_lidar_.inverse().translation();
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 3) = -hat<double>(lever);
  // Both blocks are map-frame vectors: rotate them into the start frame.
  Mat6 Rs = Mat6::Zero();
  Rs.block<3, 3>(0, 0) = Rs.block<3, 3>(3, 3) = T_start_map_.rotation();
  est->covariance = Rs * J * cov_lidar * J.transpose() * Rs.transpose();
}

void MarsOdometry::keep_sweep(const Scan& scan, const Iso3& T_map_lidar_end) {
  sweep_.spline = spline_;  // a few control points
  sweep_.stamp = scan.stamp;
  sweep_.points = scan.points.size();
  sweep_.tmax = 1.5 * scan.period;
  sweep_.T_base_end = T_base_lidar_ * T_map_lidar_end.inverse();
}

MarsOdometry::PoseTable::PoseTable(const Sweep& sweep, WorkerPool* pool) : tmax(sweep.tmax), poses(kSize) {
  // Blocks of entries are independent: the pool's threads share them.
  constexpr int kBlock = 64;
  parallel_for(pool, kSize / kBlock, [&](int b, int) {
    for (int k = b * kBlock; k < (b + 1) * kBlock; ++k)
      poses[static_cast<size_t>(k)] = to_iso(sweep.spline.sample(sweep.stamp + tmax * (k + 0.5) / kSize));
  });
}

void MarsOdometry::maybe_keyframe(const Scan& scan, const Iso3& T_map_lidar_end) {
  const double moved = (T_map_lidar_end.translation() - last_keyframe_.translation()).norm();
  const double turned = Eigen::AngleAxisd(last_keyframe_.rotation().transpose() * T_map_lidar_end.rotation()).angle();
  const bool keyframe = keyframes_added_ == 0 || moved > cfg_.keyframe_distance || turned > cfg_.keyframe_angle;
  if (!keyframe) return;
  // The keyframe's points in the map frame, each at its own time (blocks of points on the pool).
  const PoseTable table(sweep_, &pool_);
  std::vector<Eigen::Vector3f> in_map(scan.points.size());
  constexpr size_t kPointBlock = 8192;
  const size_t n = scan.points.size();
  pool_.parallel_for(static_cast<int>((n + kPointBlock - 1) / kPointBlock), [&](int b, int) {
    for (size_t i = static_cast<size_t>(b) * kPointBlock; i < std::min(n, static_cast<size_t>(b + 1) * kPointBlock); ++i)
      in_map[i] = table.in_map(scan.points[i]).cast<float>();
  });
  // Inserting (and recentring) takes longer than registering a sweep; on
  // its own thread it overlaps the loop's use of this estimate instead of
  // delaying it. The next process() waits for it, so every registration
  // sees the same map as if it had run inline.
  const Eigen::Vector3d at = T_map_lidar_end.translation();
  map_update_ = std::async(std::launch::async, [this, pts = std::move(in_map), at]() mutable {
    map_.add_keyframe(std::move(pts), at, &pool_);
  });
  last_keyframe_ = T_map_lidar_end;
  ++keyframes_added_;
}

std::vector<Vec3f> MarsOdometry::deskewed_last_scan(const Scan& scan) const {
  if (sweep_.points == 0 || scan.stamp != sweep_.stamp || scan.points.size() != sweep_.points)
    throw std::invalid_argument("mars odometry: deskewed_last_scan() needs the scan last given to process()");
  const PoseTable table(sweep_, nullptr);
  std::vector<Vec3f> out(scan.points.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = (sweep_.T_base_end * table.in_map(scan.points[i])).cast<float>();
  return out;
}

void MarsOdometry::finish_map_update() const {
  if (map_update_.valid()) map_update_.get();
}

}  // namespace kestrel::mars
