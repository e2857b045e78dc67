#include "synthetic_flight.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace kestrel::ekf::testing {
namespace {

// Minimum-jerk blend s(tau) and its derivatives.
double blend(double tau, int d) {
  tau = std::clamp(tau, 0.0, 1.0);
  switch (d) {
    case 0: return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    case 1: return 30 * tau * tau * (1 - tau) * (1 - tau);
    default: return 60 * tau * (1 - tau) * (1 - 2 * tau);
  }
}

// Small wobble of a hovering multirotor (gusts, controller noise).
const Vec3 kWobbleAmp(0.03, 0.025, 0.015), kWobbleFreq(0.31, 0.47, 0.23);

Quat small_rotation(const Vec3& r) {
  const double a = r.norm();
  return a < 1e-15 ? Quat::Identity() : Quat(Eigen::AngleAxisd(a, r / a));
}

}  // namespace

ControlTestFlight::ControlTestFlight() {
  const std::vector<Vec3> targets = {Vec3(0, 0, 1.5), Vec3(3, 0, 1.5), Vec3(3, 3, 2.0), Vec3(0, 3, 1.5),
                                     Vec3(1.5, 1.5, 2.5), Vec3(0, 0, 1.5)};
  double t = 2.0;  // hover first
  for (size_t i = 1; i < targets.size(); ++i) {
    const double L = (targets[i] - targets[i - 1]).norm();
    const double T = 1.875 * L / 0.95;  // minimum-jerk peak speed = 1.875 L / T <= 1 m/s
    legs_.push_back({t, T, targets[i - 1], targets[i]});
    t += T + 4.0;  // hold at the target
  }
  duration_ = t;
}

Vec3 ControlTestFlight::pva(double t, int d) const {
  Vec3 out = d == 0 ? legs_.front().from : Vec3::Zero();
  for (const auto& l : legs_) {
    const double tau = (t - l.t0) / l.T;
    if (tau <= 0.0) break;
    if (d == 0) out = l.from + (l.to - l.from) * blend(tau, 0);
    else if (tau < 1.0) out = (l.to - l.from) * blend(tau, d) / std::pow(l.T, d);
    else out.setZero();
  }
  for (int i = 0; i < 3; ++i) {
    const double w = 2 * M_PI * kWobbleFreq[i];
    const double ph = w * t;
    out[i] += kWobbleAmp[i] * (d == 0 ? std::sin(ph) : d == 1 ? w * std::cos(ph) : -w * w * std::sin(ph));
  }
  return out;
}

Vec3 VerticalBobFlight::pva(double t, int d) const {
  const double w = 2 * M_PI / period_;
  const double c = std::cos(w * t), s = std::sin(w * t);
  const double z = d == 0 ? altitude_ - amplitude_ * c : d == 1 ? amplitude_ * w * s : amplitude_ * w * w * c;
  return Vec3(0.0, 0.0, z);
}

Quat Flight::attitude(double t) const {
  // A multirotor tilts its thrust axis along a + g; the yaw turns slowly.
  const Vec3 zb = (pva(t, 2) + Vec3(0, 0, 9.81)).normalized();
  const double yaw = 0.3 + 0.5 * std::sin(2 * M_PI * t / 40.0);
  const Vec3 xc(std::cos(yaw), std::sin(yaw), 0);
  const Vec3 yb = zb.cross(xc).normalized();
  Mat3 R;
  R.col(0) = yb.cross(zb);
  R.col(1) = yb;
  R.col(2) = zb;
  return Quat(R).normalized();
}

Truth Flight::at(double t) const {
  Truth s;
  s.t = t;
  s.p = pva(t, 0);
  s.v = pva(t, 1);
  s.a = pva(t, 2);
  s.q = attitude(t);
  const double h = 1e-4;
  const Eigen::AngleAxisd d(s.q.conjugate() * attitude(t + h));
  s.omega = d.axis() * d.angle() / h;
  return s;
}

std::vector<Event> make_events(const Flight& flight, const SensorConfig& s) {
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss3 = [&](double sigma) {
    Vec3 g;  // drawn in a fixed order: the same seed gives the same data with any compiler
    for (int i = 0; i < 3; ++i) g[i] = n01(rng) * sigma;
    return g;
  };
  std::vector<Event> ev;

  const double dt = 1.0 / s.imu_rate;
  Vec3 bias = s.accel_bias0;
  Vec3 slow = Vec3::Zero();
  const double tau_slow = 5.0, phi = std::exp(-dt / tau_slow);
  for (double t = 0.0; t <= flight.duration(); t += dt) {
    const Truth tr = flight.at(t);
    bias += gauss3(s.accel_bias_walk * std::sqrt(dt));
    slow = phi * slow + gauss3(s.attitude_slow * std::sqrt(1 - phi * phi));
    Event e;
    e.arrival = t;
    e.is_imu = true;
    e.imu.t = t;
    e.imu.specific_force =
        tr.q.conjugate() * (tr.a + Vec3(0, 0, s.gravity)) + bias + gauss3(s.accel_density * std::sqrt(s.imu_rate));
    e.imu.angular_velocity = tr.omega + gauss3(s.gyro_noise);
    // The IMU reports its attitude in its own yaw reference: map = Rz(ref + drift t) * imu.
    const Quat to_imu(Eigen::AngleAxisd(-(s.imu_yaw_reference - s.imu_yaw_drift * t), Vec3::UnitZ()));
    e.imu.orientation = (to_imu * tr.q * small_rotation(slow + gauss3(s.attitude_white))).normalized();
    ev.push_back(e);
  }
  for (double t = s.odom_phase; t <= flight.duration(); t += 1.0 / s.odom_rate) {
    const Truth tr = flight.at(t);
    // Noise drawn before the dropout check: a dropout run sees the same noise otherwise.
    const Vec3 dp = gauss3(s.odom_sigma), dr = gauss3(s.odom_rot_sigma);
    if (t >= s.dropout_start && t < s.dropout_end) continue;
    Event e;
    e.is_imu = false;
    e.arrival = t + s.odom_latency;
    e.odom.t = t;
    e.odom.pose.position = tr.p + dp;
    e.odom.pose.orientation = (tr.q * small_rotation(dr)).normalized();
    e.odom.covariance.setZero();
    const double claimed = s.odom_reported_sigma < 0.0 ? s.odom_sigma : s.odom_reported_sigma;
    e.odom.covariance.topLeftCorner<3, 3>() = Mat3::Identity() * claimed * claimed;
    e.odom.covariance.bottomRightCorner<3, 3>() = Mat3::Identity() * s.odom_rot_sigma * s.odom_rot_sigma;
    ev.push_back(e);
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) {
    if (a.arrival != b.arrival) return a.arrival < b.arrival;
    return a.is_imu && !b.is_imu;
  });
  return ev;
}

}  // namespace kestrel::ekf::testing

namespace kestrel::ekf::testing {

double velocity_rmse(const std::vector<Sample>& s, double t_from, double t_to) {
  double sum = 0.0;
  long n = 0;
  for (const auto& x : s)
    if (x.valid && x.t >= t_from && x.t <= t_to) {
      sum += (x.v - x.v_true).squaredNorm();
      ++n;
    }
  return n ? std::sqrt(sum / n) : INFINITY;
}

Vec3 velocity_rmse_axes(const std::vector<Sample>& s, double t_from, double t_to) {
  Vec3 sum = Vec3::Zero();
  long n = 0;
  for (const auto& x : s)
    if (x.valid && x.t >= t_from && x.t <= t_to) {
      sum += (x.v - x.v_true).cwiseAbs2();
      ++n;
    }
  return n ? Vec3((sum / n).cwiseSqrt()) : Vec3::Constant(INFINITY);
}

double max_velocity_error(const std::vector<Sample>& s, double t_from, double t_to) {
  double m = 0.0;
  for (const auto& x : s)
    if (x.t >= t_from && x.t <= t_to) m = std::max(m, x.valid ? (x.v - x.v_true).norm() : INFINITY);
  return m;
}

}  // namespace kestrel::ekf::testing
