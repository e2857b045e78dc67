// The odometry slot's cases (kestrel/slots/odometry.hpp): bad sweeps are
// refused or flagged, never a crash; estimates are finite, at the sweep's
// end, still for a still scene, and a real sweep's known motion is found.
#include <cmath>
#include <limits>
#include <sstream>

#include "cases.hpp"
#include "kestrel/slots/odometry.hpp"
#include "scenes.hpp"

namespace kestrel::testing {

namespace {

const float kNaNf = std::numeric_limits<float>::quiet_NaN();

std::shared_ptr<Odometry> make_odometry(ConformanceSubject& s) { return s.make<Odometry>(); }

// A plugin that reads the simulator's truth estimates from it, not from the
// sweep's geometry: the cases about what a sweep's points show skip it.
void skip_if_truth_reader(ConformanceSubject& s) {
  if (s.info().flags & kNeedsGroundTruth)
    skip("the plugin estimates from the simulator's truth (kNeedsGroundTruth), not from the sweep's points");
}

Scan still_room(double stamp, uint64_t seq) { return scenes::room_scan(Iso3::Identity(), stamp, seq); }

enum class Taken { Rejected, Initialising, Estimate };
struct Outcome {
  Taken taken;
  std::optional<OdometryEstimate> estimate;
  std::string why;
};

// A scan offered; the clear rejection the contract allows is std::invalid_argument.
Outcome offer(Odometry& o, const Scan& scan, const std::string& what) {
  try {
    auto e = o.on_scan(scan);
    return {e ? Taken::Estimate : Taken::Initialising, e, ""};
  } catch (const std::invalid_argument& e) {
    return {Taken::Rejected, std::nullopt, e.what()};
  } catch (const std::exception& e) {
    fail(what + ": on_scan() threw " + std::string(e.what()) + ", not std::invalid_argument");
  }
}

bool finite(const OdometryEstimate& e) {
  return std::isfinite(e.t) && e.pose.position.allFinite() && all_finite(e.pose.orientation) && e.covariance.allFinite();
}

std::string must_reject(Odometry& o, const Scan& scan, const std::string& what) {
  const Outcome r = offer(o, scan, what);
  require(r.taken == Taken::Rejected, what + " was taken (" + std::string(r.estimate ? "an estimate" : "initialising") +
                                          "): the contract says std::invalid_argument");
  return r.why;
}

std::string empty_scan(ConformanceSubject& s) {
  auto o = make_odometry(s);
  Scan e;
  e.stamp = 0.0;
  const std::string why = must_reject(*o, e, "an empty first scan");
  offer(*o, still_room(0.1, 1), "a good scan after the empty one");
  Scan later;
  later.stamp = 0.2;
  later.seq = 2;
  must_reject(*o, later, "an empty scan after a good one");
  return why;
}

std::string single_point(ConformanceSubject& s) {
  skip_if_truth_reader(s);
  auto o = make_odometry(s);
  offer(*o, still_room(0.0, 0), "a good scan");
  offer(*o, still_room(0.1, 1), "a good scan");
  Scan one = still_room(0.2, 2);
  one.points.resize(1);
  const Outcome r = offer(*o, one, "a single-point scan");
  if (r.taken == Taken::Rejected) return "rejected: " + r.why;
  if (r.taken == Taken::Initialising) return "no estimate";
  require(finite(*r.estimate), "a single-point scan gave a non-finite estimate");
  require(r.estimate->degenerate, "a single-point scan gave an estimate not flagged degenerate");
  return "flagged degenerate: " + r.estimate->note;
}

std::string nan_points(ConformanceSubject& s) {
  auto o = make_odometry(s);
  offer(*o, still_room(0.0, 0), "a good scan");
  Scan holed = still_room(0.1, 1);
  for (size_t k = 0; k < holed.points.size(); k += 7) holed.points[k].x = holed.points[k].y = holed.points[k].z = kNaNf;
  const Outcome r = offer(*o, holed, "a scan with NaN coordinates");
  if (r.taken == Taken::Rejected) return "rejected: " + r.why;
  if (r.estimate) require(finite(*r.estimate), "NaN coordinates reached the estimate");
  return "dropped as missing returns";
}

std::string nan_times(ConformanceSubject& s) {
  auto o = make_odometry(s);
  offer(*o, still_room(0.0, 0), "a good scan");
  Scan bad = still_room(0.1, 1);
  for (size_t k = 0; k < bad.points.size(); k += 11) bad.points[k].time = kNaNf;
  return must_reject(*o, bad, "a scan with NaN point times");
}

std::string time_reversed(ConformanceSubject& s) {
  auto o = make_odometry(s);
  offer(*o, still_room(1.0, 0), "a good scan");
  offer(*o, still_room(1.1, 1), "a good scan");
  return must_reject(*o, still_room(0.5, 2), "a scan stamped before the previous one");
}

std::string estimate_finite(ConformanceSubject& s) {
  auto o = make_odometry(s);
  int estimates = 0;
  for (int k = 0; k < 6; ++k) {
    // A slow walk through the room: 5 cm and 0.5 deg of yaw per sweep.
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(0.05 * k, 0.02 * k, 0.0);
    T.linear() = Eigen::AngleAxisd(0.5 * M_PI / 180.0 * k, Vec3::UnitZ()).toRotationMatrix();
    const Scan scan = scenes::room_scan(T, 0.1 * k, static_cast<uint64_t>(k));
    const Outcome r = offer(*o, scan, "a good scan");
    require(r.taken != Taken::Rejected, "a good scan was rejected: " + r.why);
    if (!r.estimate) continue;
    ++estimates;
    require(finite(*r.estimate), "sweep " + std::to_string(k) + ": a non-finite estimate");
    require(std::abs(r.estimate->t - scan.end_time()) <= 1e-6,
            "sweep " + std::to_string(k) + ": the estimate is at t = " + std::to_string(r.estimate->t) +
                ", the contract says scan.end_time() = " + std::to_string(scan.end_time()));
  }
  require(estimates > 0, "no estimate in 6 sweeps of a well-constrained room");
  return std::to_string(estimates) + " estimates";
}

std::string static_scene(ConformanceSubject& s) {
  auto o = make_odometry(s);
  double worst_m = 0, worst_rad = 0;
  for (int k = 0; k < 6; ++k) {
    const Outcome r = offer(*o, still_room(0.1 * k, static_cast<uint64_t>(k)), "a good scan");
    require(r.taken != Taken::Rejected, "a good scan was rejected: " + r.why);
    if (!r.estimate) continue;
    worst_m = std::max(worst_m, r.estimate->pose.position.norm());
    worst_rad = std::max(worst_rad, Eigen::AngleAxisd(r.estimate->pose.orientation.normalized()).angle());
  }
  std::ostringstream m;
  m << "moved " << worst_m * 1000 << " mm, " << worst_rad * 180 / M_PI << " deg";
  require(worst_m <= 0.01 && worst_rad <= 0.2 * M_PI / 180.0, "the same scene six times " + m.str() +
                                                                 " (allowed: 10 mm, 0.2 deg)");
  return m.str();
}

// A real OS1 sweep (Newer College, deskewed by its source), seen again from
// a known pose: the motion between two sweeps at 1 m/s and 15 deg/s.
std::string real_motion(ConformanceSubject& s) {
  skip_if_truth_reader(s);
  const std::string file = s.real_lidar_dir() + "/newer_college_06/deskewed_00.pcd";
  const std::vector<Vec3f> cloud = scenes::read_pcd_xyz(file);
  Iso3 motion = Iso3::Identity();
  motion.translation() = Vec3(0.08, -0.05, 0.01);
  motion.linear() = Eigen::AngleAxisd(1.5 * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3f inv = motion.inverse().cast<float>();
  Scan a, b;
  a.stamp = 0.0;
  b.stamp = 0.1;
  b.seq = 1;
  for (const Vec3f& p : cloud) {
    if (!p.allFinite()) continue;
    // Each cloud as measured at its sweep's end: the pose the estimate is of.
    LidarPoint q;
    q.time = static_cast<float>(a.period);
    q.x = p.x(), q.y = p.y(), q.z = p.z();
    a.points.push_back(q);
    const Vec3f m = inv * p;
    q.x = m.x(), q.y = m.y(), q.z = m.z();
    b.points.push_back(q);
  }
  auto o = make_odometry(s);
  offer(*o, a, file);
  const Outcome r = offer(*o, b, file + " moved");
  require(r.taken == Taken::Estimate, "the moved sweep gave no estimate" + (r.why.empty() ? "" : ": " + r.why));
  const Iso3 got = r.estimate->pose.iso();
  const double dm = (got.translation() - motion.translation()).norm();
  const double drad = Eigen::AngleAxisd(got.linear().transpose() * motion.linear()).angle();
  std::ostringstream m;
  m << "off by " << dm * 1000 << " mm, " << drad * 180 / M_PI << " deg (" << a.points.size() << " points)";
  require(dm <= 0.03 && drad <= 0.5 * M_PI / 180.0, "a real sweep moved by 94 mm and 1.5 deg was estimated " + m.str() +
                                                       " (allowed: 30 mm, 0.5 deg)");
  return m.str();
}

}  // namespace

void add_odometry_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"odometry.empty_scan.rejected", "a scan with no points: std::invalid_argument", true, empty_scan});
  out.push_back({"odometry.single_point_scan.handled",
                 "a single-point scan: std::invalid_argument, no estimate, or an estimate flagged degenerate", true,
                 single_point});
  out.push_back({"odometry.nan_points.rejected_or_dropped",
                 "NaN coordinates: std::invalid_argument, or dropped as missing returns (a finite estimate)", true,
                 nan_points});
  out.push_back({"odometry.nan_times.rejected", "NaN point times: std::invalid_argument", true, nan_times});
  out.push_back({"odometry.time_reversed_scan.rejected", "a stamp older than the previous scan's: std::invalid_argument",
                 true, time_reversed});
  out.push_back({"odometry.estimate.finite", "estimates of good sweeps are finite and at scan.end_time()", true,
                 estimate_finite});
  out.push_back({"odometry.static_scene.no_motion", "the same scene again and again: no motion (10 mm, 0.2 deg)", true,
                 static_scene});
  out.push_back({"odometry.real_scan.rigid_motion_recovered",
                 "a real sweep seen again from a known pose: that motion (30 mm, 0.5 deg)", false, real_motion});
}

}  // namespace kestrel::testing
