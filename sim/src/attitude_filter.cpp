#include "kestrel/sim/attitude_filter.hpp"

#include <cmath>
#include <stdexcept>

#include "kestrel/sim/dynamics.hpp"

namespace kestrel::sim {

void AttitudeFilterConfig::validate() const {
  if (!(kp >= 0 && std::isfinite(kp))) throw std::invalid_argument("attitude filter: kp must be >= 0");
  if (!(ki >= 0 && std::isfinite(ki))) throw std::invalid_argument("attitude filter: ki must be >= 0");
  if (!(gate > 0)) throw std::invalid_argument("attitude filter: gate must be > 0");
}

AttitudeFilter::AttitudeFilter(const AttitudeFilterConfig& config) : config_(config) { config_.validate(); }

void AttitudeFilter::reset(const Quat& initial) {
  q_ = initial.normalized();
  integral_.setZero();
}

void AttitudeFilter::update(const Vec3& gyro, const Vec3& specific_force, double dt) {
  if (!(dt > 0.0)) return;
  Vec3 correction = Vec3::Zero();
  const double f = specific_force.norm();
  if (f > 1e-6 && std::abs(f - kGravity) < config_.gate) {
    // Error between the measured and the estimated direction of "up" in the body.
    const Vec3 measured_up = specific_force / f;
    const Vec3 estimated_up = q_.conjugate() * Vec3::UnitZ();
    const Vec3 e = measured_up.cross(estimated_up);
    integral_ += config_.ki * e * dt;  // converges to minus the gyro bias
    correction = config_.kp * e;
  }
  const Vec3 w = gyro + integral_ + correction;
  const double angle = w.norm() * dt;
  if (angle > 1e-15) q_ = (q_ * Quat(Eigen::AngleAxisd(angle, w.normalized()))).normalized();
}

}  // namespace kestrel::sim
