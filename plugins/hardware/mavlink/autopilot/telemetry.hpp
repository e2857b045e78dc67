#pragma once
// What the autopilot tells, in Kestrel's frames and on the host's clock:
// the IMU (HIGHRES_IMU, else SCALED_IMU) with the fused attitude
// (ATTITUDE_QUATERNION) attached, the vertical speed (LOCAL_POSITION_NED),
// the battery (SYS_STATUS), the RC sticks and switches (RC_CHANNELS) and
// what it said (STATUSTEXT). The map frame is the vehicle at its first
// attitude: x its heading then, z up (frames.hpp).
#include <cstdint>
#include <limits>
#include <utility>
#include <optional>
#include <string>
#include <vector>

#include "frame.hpp"
#include "frames.hpp"
#include "kestrel/ground_truth.hpp"
#include "kestrel/types.hpp"
#include "time_sync.hpp"

namespace kestrel::mavlink {

class Telemetry {
 public:
  /// A frame that arrived at host time `now_ns`, with the clock sync so far.
  void on_frame(const Frame& f, int64_t now_ns, const TimeSync& sync);

  /// The IMU samples since the last call, stamped on the host's clock (ns).
  struct Stamped {
    int64_t host_ns;
    ImuSample imu;
  };
  std::vector<Stamped> take_imu() { return std::exchange(imu_, {}); }

  bool has_attitude() const { return attitude_ns_ > 0; }
  /// base_link (FLU) in the map frame, from the latest attitude.
  Eigen::Matrix3d attitude() const { return r_map_; }
  /// The heading the map frame's x is, in the autopilot's ENU.
  double heading0() const { return heading0_; }
  /// Up positive (m/s), and whether it came from the autopilot's estimate within `fresh_ns`.
  std::optional<double> climb_rate(int64_t now_ns, int64_t fresh_ns = 200'000'000) const;
  /// The autopilot's local position, in the map frame (SITL truth only).
  std::optional<TruthState> local_state() const { return local_; }

  double battery_voltage() const { return battery_v_; }
  double battery_remaining() const { return battery_rem_; }
  /// RC channel n (1-based) in microseconds, 0 when unknown or unused.
  uint16_t rc(int n) const;
  const std::string& last_said() const { return said_; }
  int64_t last_rc_ns() const { return rc_ns_; }

 private:
  int64_t stamp(int64_t autopilot_ns, int64_t now_ns, const TimeSync& sync) const;
  Eigen::Matrix3d r_map_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rates_flu_ = Eigen::Vector3d::Zero();
  bool heading_set_ = false;
  double heading0_ = 0;
  int64_t attitude_ns_ = 0;
  std::vector<Stamped> imu_;
  std::optional<double> climb_;
  int64_t climb_ns_ = 0;
  std::optional<Eigen::Vector3d> origin_enu_;
  std::optional<TruthState> local_;
  double battery_v_ = std::numeric_limits<double>::quiet_NaN(), battery_rem_ = -1;
  std::vector<uint16_t> rc_;
  int64_t rc_ns_ = 0;
  std::string said_;
};

}  // namespace kestrel::mavlink
