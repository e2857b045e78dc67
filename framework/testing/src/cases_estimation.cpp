// The estimation slot's cases (kestrel/slots/estimation.hpp): NaN inputs
// rejected and counted, a vehicle at rest estimated at rest, late odometry
// applied at its own stamp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cases.hpp"
#include "kestrel/slots/estimation.hpp"

namespace kestrel::testing {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

ImuSample resting_imu(double t) {
  ImuSample s;
  s.t = t;
  s.specific_force = Vec3(0, 0, 9.80665);
  s.orientation_std = 0.01;
  return s;
}

OdometryEstimate resting_odometry(double t) {
  OdometryEstimate o;
  o.t = t;
  o.covariance = Mat6::Identity() * 1e-4;
  return o;
}

// An estimator whose clock the case drives, as the executive's loop does.
struct Driven {
  std::shared_ptr<Estimation> e;
  RecordingContext* ctx;
  void imu(const ImuSample& s) {
    ctx->t = std::max(ctx->t, std::isfinite(s.t) ? s.t : 0.0);
    e->on_imu(s);
  }
  void odometry(const OdometryEstimate& o) { e->on_odometry(o); }  // arrives now, stamped when it was measured
  Estimation* operator->() { return e.get(); }
};

Driven make_estimation(ConformanceSubject& s) {
  RecordingContext& ctx = s.new_context();
  return {s.make<Estimation>(s.params(), ctx), &ctx};
}

// A vehicle at rest at the origin: IMU at 200 Hz, odometry at 10 Hz, up to t_end.
void feed_rest(Driven& e, double t0, double t_end) {
  for (int k = 0; t0 + 0.005 * k <= t_end + 1e-9; ++k) {
    const double t = t0 + 0.005 * k;
    e.imu(resting_imu(t));
    if (k % 20 == 0) e.odometry(resting_odometry(t));
  }
}

bool finite(const VehicleState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.acceleration.allFinite() && all_finite(s.orientation);
}

std::string nan_imu(ConformanceSubject& s) {
  Driven e = make_estimation(s);
  feed_rest(e, 0.0, 1.0);
  const int before = e->health().rejected;
  ImuSample a = resting_imu(1.005);
  a.specific_force.x() = kNaN;
  ImuSample b = resting_imu(1.010);
  b.angular_velocity.z() = kNaN;
  ImuSample c = resting_imu(1.015);
  c.orientation.w() = kNaN;
  for (const auto& x : {a, b, c}) e.imu(x);
  const int rejected = e->health().rejected - before;
  require(rejected == 3, std::to_string(rejected) + " of 3 NaN IMU samples counted as rejected");
  const VehicleState st = e->state(1.02);
  require(finite(st), "NaN IMU samples reached the state");
  return "";
}

std::string nan_odometry(ConformanceSubject& s) {
  Driven e = make_estimation(s);
  feed_rest(e, 0.0, 1.0);
  const int before = e->health().rejected;
  OdometryEstimate a = resting_odometry(1.0);
  a.pose.position.y() = kNaN;
  OdometryEstimate b = resting_odometry(1.0);
  b.covariance(2, 2) = kNaN;
  OdometryEstimate c = resting_odometry(1.0);
  c.pose.orientation.x() = kNaN;
  for (const auto& x : {a, b, c}) e.odometry(x);
  const int rejected = e->health().rejected - before;
  require(rejected == 3, std::to_string(rejected) + " of 3 NaN odometry estimates counted as rejected");
  require(finite(e->state(1.0)), "NaN odometry reached the state");
  return "";
}

std::string rest_stays_at_rest(ConformanceSubject& s) {
  Driven e = make_estimation(s);
  feed_rest(e, 0.0, 3.0);
  const VehicleState st = e->state(3.0);
  require(st.valid, "no valid state after 3 s of IMU and odometry at rest");
  require(finite(st), "a non-finite state");
  std::ostringstream m;
  m << "|p| " << st.position.norm() << " m, |v| " << st.velocity.norm() << " m/s";
  require(st.position.norm() <= 0.05 && st.velocity.norm() <= 0.05, "a vehicle at rest at the origin estimated at " + m.str());
  const VehicleState ahead = e->state(3.5);
  require(finite(ahead) && ahead.position.norm() <= 0.1, "predicted 0.5 s ahead: not finite or drifting");
  return m.str();
}

// Odometry arrives after the IMU samples of its own time (a LiDAR sweep
// takes time to register): it is applied at odom.t, not rejected as stale.
std::string late_odometry(ConformanceSubject& s) {
  Driven e = make_estimation(s);
  feed_rest(e, 0.0, 2.0);
  for (int k = 1; k <= 10; ++k) e.imu(resting_imu(2.0 + 0.005 * k));  // IMU runs on to 2.05
  const int before = e->health().rejected;
  e.odometry(resting_odometry(2.02));  // 30 ms late
  const EstimatorHealth h = e->health();
  require(h.rejected == before, "odometry 30 ms older than the newest IMU sample was rejected: " +
                                   (h.reason.empty() ? e->report().dump().substr(0, 300) : h.reason));
  require(std::abs(h.last_odometry_t - 2.02) <= 1e-9,
          "health().last_odometry_t is " + std::to_string(h.last_odometry_t) + " after odometry stamped 2.02");
  require(finite(e->state(2.05)), "late odometry made the state non-finite");
  return "";
}

}  // namespace

void add_estimation_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"estimation.nan_imu.rejected", "NaN in an IMU sample: rejected and counted in health().rejected", true,
                 nan_imu});
  out.push_back({"estimation.nan_odometry.rejected",
                 "NaN in an odometry pose or covariance: rejected and counted in health().rejected", true, nan_odometry});
  out.push_back({"estimation.output.at_rest",
                 "a vehicle at rest is estimated valid, finite and at rest (5 cm, 5 cm/s), also predicted ahead", true,
                 rest_stays_at_rest});
  out.push_back({"estimation.late_odometry.applied_at_stamp",
                 "odometry older than the newest IMU sample is applied at odom.t (health().last_odometry_t)", true,
                 late_odometry});
}

}  // namespace kestrel::testing
