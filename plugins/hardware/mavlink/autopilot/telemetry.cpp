#include "telemetry.hpp"

#include <cmath>

namespace kestrel::mavlink {
namespace {

Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
constexpr double kG = 9.80665;

}  // namespace

int64_t Telemetry::stamp(int64_t autopilot_ns, int64_t now_ns, const TimeSync& sync) const {
  // Before the first TIMESYNC answer, and for a stamp the sync puts in the
  // future, the arrival time is the best there is.
  if (!sync.offset()) return now_ns;
  const int64_t h = sync.host_of(autopilot_ns);
  return h > now_ns ? now_ns : h;
}

void Telemetry::on_frame(const Frame& f, int64_t now_ns, const TimeSync& sync) {
  if (auto a = decode<AttitudeQuaternion>(f)) {
    const Eigen::Quaterniond q(a->q[0], a->q[1], a->q[2], a->q[3]);
    if (q.norm() < 0.5 || !std::isfinite(q.norm())) return;  // a zero quaternion: no estimate yet
    const Eigen::Matrix3d r_enu = enu_flu_of(q.normalized());
    if (!heading_set_) {
      heading0_ = heading_of(r_enu);
      heading_set_ = true;
    }
    r_map_ = rz(-heading0_) * r_enu;
    rates_flu_ = flu_of_frd(Eigen::Vector3d(a->rates[0], a->rates[1], a->rates[2]));
    attitude_ns_ = now_ns;
    return;
  }
  auto push_imu = [&](int64_t autopilot_ns, const Eigen::Vector3d& acc_frd, const Eigen::Vector3d& gyro_frd) {
    if (!acc_frd.allFinite() || !gyro_frd.allFinite()) return;
    ImuSample s;
    s.specific_force = flu_of_frd(acc_frd);
    s.angular_velocity = flu_of_frd(gyro_frd);
    s.has_orientation = has_attitude() && now_ns - attitude_ns_ < 100'000'000;
    s.orientation = Quat(r_map_);
    imu_.push_back({stamp(autopilot_ns, now_ns, sync), s});
  };
  if (auto h = decode<HighresImu>(f)) {
    push_imu(static_cast<int64_t>(h->time_usec) * 1000, Eigen::Vector3d(h->acc[0], h->acc[1], h->acc[2]),
             Eigen::Vector3d(h->gyro[0], h->gyro[1], h->gyro[2]));
    return;
  }
  if (auto s = decode<ScaledImu>(f)) {
    push_imu(static_cast<int64_t>(s->time_boot_ms) * 1'000'000,
             Eigen::Vector3d(s->acc[0], s->acc[1], s->acc[2]) * (kG / 1000.0),
             Eigen::Vector3d(s->gyro[0], s->gyro[1], s->gyro[2]) / 1000.0);
    return;
  }
  if (auto l = decode<LocalPositionNed>(f)) {
    const Eigen::Vector3d p_enu = ned_enu() * Eigen::Vector3d(l->p[0], l->p[1], l->p[2]);
    const Eigen::Vector3d v_enu = ned_enu() * Eigen::Vector3d(l->v[0], l->v[1], l->v[2]);
    if (!p_enu.allFinite() || !v_enu.allFinite()) return;
    climb_ = v_enu.z();
    climb_ns_ = now_ns;
    if (!origin_enu_) origin_enu_ = p_enu;
    TruthState t;
    t.t = static_cast<double>(now_ns) * 1e-9;
    t.pose.position = rz(-heading0_) * (p_enu - *origin_enu_);
    t.pose.orientation = Quat(r_map_);
    t.velocity = rz(-heading0_) * v_enu;
    t.angular_velocity = rates_flu_;
    local_ = t;
    return;
  }
  if (auto s = decode<SysStatus>(f)) {
    battery_v_ = s->voltage_battery == UINT16_MAX ? std::numeric_limits<double>::quiet_NaN() : s->voltage_battery / 1000.0;
    battery_rem_ = s->battery_remaining < 0 ? -1.0 : s->battery_remaining / 100.0;
    return;
  }
  if (auto r = decode<RcChannels>(f)) {
    rc_.assign(r->raw.begin(), r->raw.begin() + std::min<size_t>(r->chancount, r->raw.size()));
    rc_ns_ = now_ns;
    return;
  }
  if (auto t = decode<StatusText>(f)) said_ = t->str();
}

std::optional<double> Telemetry::climb_rate(int64_t now_ns, int64_t fresh_ns) const {
  if (!climb_ || now_ns - climb_ns_ > fresh_ns) return std::nullopt;
  return climb_;
}

uint16_t Telemetry::rc(int n) const {
  if (n < 1 || static_cast<size_t>(n) > rc_.size()) return 0;
  const uint16_t v = rc_[n - 1];
  return v == UINT16_MAX ? 0 : v;
}

}  // namespace kestrel::mavlink
