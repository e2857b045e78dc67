#pragma once
// Message types that flow between the slots (the paper's Fig. 2).
// Frames: ENU world frame `map`, FLU body frame `base_link`, SI units, Eigen quaternions.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kestrel {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// A rigid pose: body (or sensor) frame expressed in the parent frame.
struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();

  Iso3 iso() const {
    Iso3 T = Iso3::Identity();
    T.linear() = orientation.normalized().toRotationMatrix();
    T.translation() = position;
    return T;
  }
  static Pose from_iso(const Iso3& T) {
    Pose p;
    p.position = T.translation();
    p.orientation = Quat(T.rotation()).normalized();
    return p;
  }
};

struct StampedPose {
  double t = 0.0;
  Pose pose;
};

/// One LiDAR return, in the LiDAR frame at the instant it was measured.
struct LidarPoint {
  float x = 0, y = 0, z = 0;
  float time = 0;       ///< seconds since Scan::stamp (the start of the sweep)
  float intensity = 0;
  uint16_t ring = 0;    ///< beam index, 0 = lowest
  uint16_t column = 0;  ///< azimuth column index in firing order
};

/// One rotating sweep. Points are NOT motion compensated: each was measured
/// at stamp + point.time, exactly as a spinning LiDAR delivers them.
struct Scan {
  uint64_t seq = 0;
  double stamp = 0.0;   ///< start of the sweep
  double period = 0.1;  ///< sweep duration
  std::vector<LidarPoint> points;
  double end_time() const { return stamp + period; }
};
using ScanPtr = std::shared_ptr<const Scan>;

/// A sweep still being taken: the points the head has fired so far, in
/// firing order (point times non-decreasing). They are final: the finished
/// Scan of the same seq and stamp starts with them, at the same addresses
/// (`points` is that scan's storage), so a consumer may read them on
/// another thread while the sweep goes on.
struct ScanProgress {
  uint64_t seq = 0;
  double stamp = 0.0;
  double period = 0.1;
  const LidarPoint* points = nullptr;
  size_t count = 0;                    ///< points fired so far
  std::shared_ptr<const void> owner;   ///< keeps `points` alive
};

/// One IMU / flight-controller sample.
struct ImuSample {
  double t = 0.0;
  Vec3 specific_force = Vec3::Zero();    ///< body frame, m/s^2 (reads +g up at rest)
  Vec3 angular_velocity = Vec3::Zero();  ///< body frame, rad/s
  Quat orientation = Quat::Identity();   ///< fused attitude body->map (yaw may drift slowly)
  /// False for a bare IMU (a recording's gyro and accelerometer alone):
  /// `orientation` is then meaningless and no consumer may use it.
  bool has_orientation = true;
  /// Roll/pitch accuracy of `orientation` as its source reports it (1 sigma,
  /// rad); 0: not reported (a consumer falls back on its own setting).
  double orientation_std = 0.0;
};

/// Output of an odometry plugin, at the scan rate.
struct OdometryEstimate {
  double t = 0.0;  ///< the time the pose refers to (normally the scan's end)
  Pose pose;       ///< base_link in map
  Mat6 covariance = Mat6::Identity() * 1e-4;  ///< [position, rotation vector] order
  bool degenerate = false;  ///< geometry constrains some direction poorly
  std::string note;         ///< why it is degenerate, for the log
};

/// Full MAV state from the estimator, at the control rate.
struct VehicleState {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
  Quat orientation = Quat::Identity();
  bool valid = false;
  double yaw() const {
    const Mat3 R = orientation.toRotationMatrix();
    return std::atan2(R(1, 0), R(0, 0));
  }
};

/// The tracker's goal for the controller (paper 3.G): target position and yaw.
struct Waypoint {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
  double yaw = 0.0;
};

/// What the DJI low-level controller accepts (paper 3.H).
struct AttitudeCommand {
  double t = 0.0;
  /// rad. Sign convention of the whole project (the controller, the simulator,
  /// the test plugins): positive roll accelerates the vehicle to its LEFT (+y
  /// of the heading frame), i.e. roll = atan2(a_y, g) as in the paper. This is
  /// the opposite of a right-hand rotation about FLU x; a hardware plugin for a
  /// vehicle with the other convention negates it.
  double roll = 0.0;
  double pitch = 0.0;       ///< rad, about the heading frame's y axis (positive = accelerate forward)
  double climb_rate = 0.0;  ///< m/s, up positive
  double yaw_rate = 0.0;    ///< rad/s, counter-clockwise positive
  bool armed = true;
};

/// A scan placed in the map frame, ready for occupancy mapping.
struct RegisteredScan {
  double t = 0.0;
  Vec3 origin = Vec3::Zero();   ///< sensor origin in map
  std::vector<Vec3f> points;    ///< end points in map
};

/// Axis-aligned box, e.g. a geofence.
struct Box {
  Vec3 min = Vec3::Constant(-1e9);
  Vec3 max = Vec3::Constant(1e9);
  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

inline bool all_finite(const Vec3& v) { return v.allFinite(); }
inline bool all_finite(const Quat& q) { return q.coeffs().allFinite() && q.norm() > 1e-6; }

}  // namespace kestrel
