#pragma once
// Whether the vehicle is on the ground, by its state estimate alone (never
// the simulator's truth), while a descent is commanded. The flight loop ends
// a landing (and stops the motors) when it says so.
//
// Two signs, whichever comes first:
// - low: the estimated height within `low_height` of the start height and
//   slow, for `low_time`;
// - stalled: the descent commanded, but no vertical motion for
//   `stall_time`, within `stall_band` of the start height. This is how a
//   vehicle's own land detector knows (the ground stops the descent), and it
//   does not need the height: LiDAR odometry drifts by decimetres in height
//   over a long flight (a campaign run of outdoor_passage sat on the ground
//   for 60 s with its estimate 0.17 m up, never "low", until land_timeout
//   disarmed it as a failure). In the air a commanded descent moves the
//   vehicle, so a stall there is not mistaken for the ground; the band keeps
//   a stall at altitude (a blocked descent) from cutting the motors.
// A normal landing is "low" a second after touchdown, before it is
// "stalled" for two: only landings the height estimate cannot see end differently.
// The band is also measured from the ground the map has under the vehicle,
// when the flight loop hands it one: the map is built in the estimate's
// frame, so its floor drifts with the height (a tunnel probe's landing after
// 120 m stood on the ground with its estimate 0.75 m up, outside the band
// from the start height, and waited 60 s to be disarmed as a failure). The
// loop hands it only during a descent flown on a live estimate (not while
// moving to a clear spot at altitude, not in a blind descent) and only a
// floor within 1 m of the start height, never a roof the vehicle is over.
#include <algorithm>
#include <cmath>
#include <limits>

namespace kestrel {

class LandDetector {
 public:
  struct Config {
    double low_height = 0.15;  ///< m above the start height that counts as on the ground
    double low_speed = 0.15;   ///< m/s, vertical, "slow"
    double low_time = 1.0;     ///< s it must stay there, slow
    double stall_band = 0.5;   ///< m above the start height within which a stall is a touchdown
    double stall_time = 2.0;   ///< s of commanded descent without vertical motion
  };

  LandDetector() = default;
  /// land_speed: the commanded descent speed (m/s); "no vertical motion" is
  /// under 0.1 m/s or under 30 % of it, whichever is less.
  LandDetector(const Config& cfg, double land_speed)
      : cfg_(cfg), stall_speed_(std::min(0.1, 0.3 * land_speed)) {}

  /// One step at time t: `landing` while a descent is commanded; the height
  /// z and vertical speed vz estimated, z_start the height at the start;
  /// `ground` the top of what the map has beneath the vehicle (NaN: nothing).
  bool update(double t, bool landing, double z, double z_start, double vz,
              double ground = std::numeric_limits<double>::quiet_NaN()) {
    const bool low = landing && z < z_start + cfg_.low_height && std::abs(vz) < cfg_.low_speed;
    const bool near_ground = z < z_start + cfg_.stall_band || z < ground + cfg_.stall_band;  // NaN: false
    const bool stalled = landing && near_ground && std::abs(vz) < stall_speed_;
    low_since_ = low ? (low_since_ < 0 ? t : low_since_) : -1;
    stalled_since_ = stalled ? (stalled_since_ < 0 ? t : stalled_since_) : -1;
    landed_ = (low && t - low_since_ >= cfg_.low_time) || (stalled && t - stalled_since_ >= cfg_.stall_time);
    return landed_;
  }
  bool landed() const { return landed_; }

 private:
  Config cfg_;
  double stall_speed_ = 0.1;
  double low_since_ = -1, stalled_since_ = -1;
  bool landed_ = false;
};

}  // namespace kestrel
