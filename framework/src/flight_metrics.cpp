#include "flight_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))]; };
  p.median = at(0.5);
  p.p95 = at(0.95);
  p.p99 = at(0.99);
  p.max = v.back();
  double s = 0;
  for (double x : v) s += x;
  p.mean = s / static_cast<double>(v.size());
  return p;
}

Json to_json(const Percentiles& p) {
  return {{"median", p.median}, {"p95", p.p95}, {"p99", p.p99}, {"max", p.max}, {"mean", p.mean}, {"count", p.count}};
}

void FlightMetrics::truth(const TruthState& s, double clearance, int collisions) {
  collisions_ = std::max(collisions_, collisions);
  min_clearance_ = std::min(min_clearance_, clearance);
  if (last_p_.allFinite()) distance_flown_ += (s.pose.position - last_p_).norm();
  last_p_ = s.pose.position;
}

void FlightMetrics::estimate(const VehicleState& est, const TruthState& truth) {
  if (!est.valid) return;
  vel_sq_ += (est.velocity - truth.velocity).squaredNorm();
  pos_sq_ += (est.position - truth.pose.position).squaredNorm();
  ++vel_n_;
}

void FlightMetrics::odometry(const Pose& odom, const TruthState& truth_then) {
  ate_sq_ += (odom.position - truth_then.pose.position).squaredNorm();
  ++ate_n_;
}

double path_distance(const Vec3& p, const std::vector<Vec3>& path) {
  if (path.empty()) return 0.0;
  if (path.size() == 1) return (path[0] - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 a = path[i], d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * d - p).norm());
  }
  return best;
}

double FlightMetrics::tracking(const Vec3& p, const std::vector<Vec3>& path) {
  if (path.empty()) return 0.0;
  const double d = path_distance(p, path);
  max_tracking_ = std::max(max_tracking_, d);
  return d;
}

void FlightMetrics::plan(double t, bool usable) {
  plan_times_.push_back(t);
  if (!usable) ++plan_failures_;
}

void FlightMetrics::control_period(double wall, double nominal) { jitter_.push_back(std::abs(wall - nominal)); }
void FlightMetrics::latency(double s) { latency_.push_back(s); }

Json FlightMetrics::summary() const {
  Json j;
  std::vector<double> ms;
  for (double t : plan_times_) ms.push_back(t * 1000.0);
  j["plan_time_ms"] = to_json(percentiles(ms));
  j["plan_failures"] = plan_failures_;
  j["velocity_rmse_mps"] = vel_n_ ? Json(std::sqrt(vel_sq_ / static_cast<double>(vel_n_))) : Json(nullptr);
  // The state estimate's own position error (the estimation slot's figure; the ATE is the odometry's).
  j["estimate_position_rmse_m"] = vel_n_ ? Json(std::sqrt(pos_sq_ / static_cast<double>(vel_n_))) : Json(nullptr);
  // The odometry's map frame is anchored at the known start pose, so no alignment is needed.
  j["odometry_ate_rmse_m"] = ate_n_ ? Json(std::sqrt(ate_sq_ / static_cast<double>(ate_n_))) : Json(nullptr);
  j["distance_flown_m"] = distance_flown_;
  if (!jitter_.empty()) {
    std::vector<double> us;
    for (double x : jitter_) us.push_back(x * 1e6);
    j["control_jitter_us"] = to_json(percentiles(us));
  }
  if (!latency_.empty()) {
    std::vector<double> ms2;
    for (double x : latency_) ms2.push_back(x * 1e3);
    j["scan_to_command_ms"] = to_json(percentiles(ms2));
  }
  return j;
}

}  // namespace kestrel
