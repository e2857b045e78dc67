#include "kestrel/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kestrel/sim/rigid_body.hpp"
#include "geometry.hpp"

namespace kestrel::sim {
namespace {

/// Independent, well-mixed seeds for each sensor's stream (SplitMix64).
uint64_t stream_seed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

constexpr double kEps = 1e-9;

Vec3 rotation_log(const Quat& q) {
  const Eigen::AngleAxisd aa(q.normalized());
  double ang = aa.angle();
  Vec3 axis = aa.axis();
  if (ang > M_PI) ang -= 2 * M_PI;
  return ang * axis;
}

}  // namespace

void SimConfig::validate() const {
  lidar.validate();
  imu.validate();
  gnss.validate();
  mav.validate();
  if (dynamics == DynamicsModel::RigidBody) rigid_body.validate();
  wind.validate();
  if (!(physics_rate_hz >= 200 && physics_rate_hz <= 10000))
    throw std::invalid_argument("sim config: physics_rate_hz must be in [200, 10000]");
  if (!(body_radius > 0)) throw std::invalid_argument("sim config: body_radius must be > 0");
  if (!(history >= 2 * lidar.period())) throw std::invalid_argument("sim config: history must cover at least two sweeps");
}

Simulator::Simulator(WorldPtr world, const SimConfig& config)
    : world_((config.validate(), std::move(world))),
      config_(config),
      lidar_rng_(stream_seed(config.seed, 0)),
      imu_rng_(stream_seed(config.seed, 1)),
      gnss_rng_(stream_seed(config.seed, 2)),
      wind_rng_(stream_seed(config.seed, 3)),
      lidar_(config.lidar),
      imu_(config.imu, imu_rng_),
      gnss_(config.gnss),
      mav_(config.dynamics == DynamicsModel::RigidBody
               ? std::unique_ptr<VehicleDynamics>(std::make_unique<RigidBodyDynamics>(config.mav, config.rigid_body))
               : std::make_unique<MavDynamics>(config.mav)),
      wind_(config.wind) {
  if (!world_) throw std::invalid_argument("Simulator: no world");
  for (const MeshSpec& m : world_->spec().meshes) has_terrain_ = has_terrain_ || m.ground;
  mav_->reset(world_->start());
  cmd_.armed = true;
  cmd_.climb_rate = 0.0;
  const TruthState s = dynamic_truth();
  record_truth(s);
  check_collision(s);
}

void Simulator::set_kinematic(MotionFn motion) {
  if (!motion) throw std::invalid_argument("Simulator::set_kinematic: empty motion function");
  motion_ = std::move(motion);
  history_.clear();
  const TruthState s = kinematic_truth(step_count_ * physics_dt());
  record_truth(s);
  check_collision(s);
}

void Simulator::command(const AttitudeCommand& cmd) {
  if (!std::isfinite(cmd.roll) || !std::isfinite(cmd.pitch) || !std::isfinite(cmd.climb_rate) ||
      !std::isfinite(cmd.yaw_rate)) {
    ++rejected_commands_;
    return;
  }
  cmd_ = cmd;
}

TruthState Simulator::dynamic_truth() const {
  const MavState& m = mav_->state();
  TruthState s;
  s.t = step_count_ * physics_dt();
  s.pose.position = m.position;
  s.pose.orientation = m.orientation();
  s.velocity = m.velocity;
  s.acceleration = m.acceleration;
  s.angular_velocity = m.angular_velocity;
  return s;
}

TruthState Simulator::kinematic_truth(double t) const {
  // Central differences: h small against the motion's time scale, large
  // against double rounding of positions of tens of metres.
  constexpr double h = 1e-3;
  const Pose p0 = motion_(t - h), p1 = motion_(t), p2 = motion_(t + h);
  if (!all_finite(p1.position) || !all_finite(p1.orientation))
    throw std::invalid_argument("Simulator: motion function returned a non-finite pose at t=" + std::to_string(t));
  TruthState s;
  s.t = t;
  s.pose = p1;
  s.pose.orientation.normalize();
  s.velocity = (p2.position - p0.position) / (2 * h);
  s.acceleration = (p2.position - 2 * p1.position + p0.position) / (h * h);
  s.angular_velocity = rotation_log(p0.orientation.normalized().conjugate() * p2.orientation.normalized()) / (2 * h);
  return s;
}

void Simulator::record_truth(const TruthState& s) {
  history_.push_back(s);
  while (history_.size() > 2 && history_.front().t < s.t - config_.history) history_.pop_front();
}

double Simulator::distance_to_geometry(const Vec3& p, double within) const {
  return world_->distance(p, time(), DistanceTo::Everything, within);
}

void Simulator::check_collision(const TruthState& s) {
  const Vec3& p = s.pose.position;
  clearance_ = world_->distance(p, s.t, DistanceTo::NotGround) - config_.body_radius;
  if (has_terrain_) {
    // The vehicle rests on terrain on its gear, which keeps base_link
    // gear_height above it; closer than half that, the body itself touches.
    const double to_terrain = world_->distance(p, s.t, DistanceTo::Terrain) - 0.5 * config_.mav.gear_height;
    clearance_ = std::min(clearance_, to_terrain);
  }
  min_clearance_ = std::min(min_clearance_, clearance_);
  if (clearance_ < 0.0) {
    if (!in_collision_) {
      CollisionEvent e;
      e.t = s.t;
      e.position = p;
      for (const ActorSpec& a : world_->spec().actors)
        if (detail::cylinder_distance(p, a.position_at(s.t), a.radius, a.height) < config_.body_radius) e.with_actor = true;
      collision_events_.push_back(e);
      in_collision_ = true;
    }
  } else if (clearance_ > 0.05) {
    in_collision_ = false;  // a small hysteresis so that grazing contact counts once
  }
}

void Simulator::physics_step() {
  const double dt = physics_dt();
  ++step_count_;
  TruthState s;
  if (motion_) {
    s = kinematic_truth(step_count_ * dt);
  } else {
    const Vec3 wind = wind_.step(dt, wind_rng_);
    const Vec3& at = mav_->state().position;
    mav_->step(cmd_, dt, wind, has_terrain_ ? world_->ground_height(at.x(), at.y()) : world_->ground_z());
    s = dynamic_truth();
  }
  record_truth(s);
  check_collision(s);
}

void Simulator::advance(double t_end, const ScanFn& on_scan, const ImuFn& on_imu, const GnssFn& on_gnss,
                        const ProgressFn& on_progress) {
  if (!std::isfinite(t_end) || t_end < t_ - kEps)
    throw std::invalid_argument("Simulator::advance: t_end " + std::to_string(t_end) + " is before the current time " +
                                std::to_string(t_));
  const double dt = physics_dt();
  const double period = config_.lidar.period();
  const LidarModel::PoseFn pose_fn = [this](double t) { return lidar_pose_at(t); };
  for (;;) {
    // The next sensor event in time order; ties go IMU, GNSS, then LiDAR.
    const double t_imu = (imu_count_ + 1) / config_.imu.rate_hz;
    const double t_gnss = config_.gnss.enabled ? (gnss_count_ + 1) / config_.gnss.rate_hz : INFINITY;
    const double t_scan = (scan_seq_ + 1) * period;
    const double t_next = std::min({t_imu, t_gnss, t_scan});
    const double until = std::min(t_next, t_end);
    while (step_count_ * dt < until - kEps) physics_step();
    if (on_scan) {  // fire the columns whose instants the path now covers
      if (!sweep_) sweep_.emplace(lidar_, t_scan - period, lidar_rng_, scan_seq_);
      sweep_->cast_before(*world_, pose_fn, history_.back().t);
    }
    if (t_next > t_end + kEps) break;
    if (t_imu <= t_next + kEps) {
      TruthState s = motion_ ? kinematic_truth(t_imu) : truth_at(t_imu);
      if (!motion_) {
        // An accelerometer integrates between its samples (delta-velocity, as
        // anti-aliased MEMS IMUs output): the mean acceleration of the interval,
        // so that a short event, the gear hitting the ground, is felt too.
        if (imu_count_ > 0) s.acceleration = (s.velocity - imu_last_velocity_) * config_.imu.rate_hz;
        imu_last_velocity_ = s.velocity;
      }
      ImuSample m = imu_.measure(s, imu_rng_);
      ++imu_count_;
      if (on_imu) on_imu(m);
    } else if (t_gnss <= t_next + kEps) {
      const TruthState s = motion_ ? kinematic_truth(t_gnss) : truth_at(t_gnss);
      const auto fix = gnss_.measure(*world_, s, gnss_rng_);
      ++gnss_count_;
      if (fix && on_gnss) on_gnss(*fix);
    } else if (on_scan) {
      ScanPtr scan = sweep_->finish_shared(*world_, pose_fn);
      const bool lost = sweep_->lost();  // the driver dropped it: nothing arrives
      sweep_.reset();
      progress_reported_ = 0;
      ++scan_seq_;
      if (!lost) on_scan(std::move(scan));
    } else {
      // Nobody listens: skip the ray casting but consume the sweep's one draw
      // (if a listener did not start it), so that later scans are the same as
      // in a run that kept them all.
      if (!sweep_) lidar_rng_();
      sweep_.reset();
      progress_reported_ = 0;
      ++scan_seq_;
    }
  }
  // The sweep under way, once per call, if it gained points in it.
  if (on_progress && on_scan && sweep_ && !sweep_->complete()) {
    ScanProgress p = sweep_->progress();
    if (p.count > progress_reported_) {
      progress_reported_ = p.count;
      on_progress(p);
    }
  }
  t_ = std::max(t_, t_end);
}

Iso3 Simulator::lidar_pose_at(double t) const {
  const TruthState s = motion_ ? kinematic_truth(t) : truth_at(t);
  return s.pose.iso() * config_.lidar.extrinsic;
}

TruthState Simulator::truth() const { return history_.back(); }

TruthState Simulator::truth_at(double t) const {
  if (t <= history_.front().t) return history_.front();
  if (t >= history_.back().t) return history_.back();
  auto it = std::lower_bound(history_.begin(), history_.end(), t, [](const TruthState& s, double v) { return s.t < v; });
  const TruthState& b = *it;
  const TruthState& a = *(it - 1);
  const double h = b.t - a.t;
  const double u = (t - a.t) / h;
  // Cubic Hermite on position and velocity: consistent with the integrator
  // well below a millimetre, where linear interpolation would bend the path.
  const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
  const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
  TruthState s;
  s.t = t;
  s.pose.position = h00 * a.pose.position + h10 * h * a.velocity + h01 * b.pose.position + h11 * h * b.velocity;
  s.pose.orientation = a.pose.orientation.slerp(u, b.pose.orientation);
  s.velocity = (1 - u) * a.velocity + u * b.velocity;
  s.acceleration = (1 - u) * a.acceleration + u * b.acceleration;
  s.angular_velocity = (1 - u) * a.angular_velocity + u * b.angular_velocity;
  return s;
}

double Simulator::clearance() const { return clearance_; }

}  // namespace kestrel::sim
