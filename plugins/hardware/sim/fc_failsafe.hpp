#pragma once
// The simulated flight controller's own failsafe (issue 24): what PX4 or the
// DJI does when the companion computer's setpoints stop, and what the
// executive's watchdog asks of the hardware when its loop stalls
// (Hardware::failsafe). Without a position source of its own (GNSS-denied)
// it holds the attitude level: hover for a moment, descend at a fixed rate,
// cut the motors on touchdown. Wind drifts it, as it would the real one.
#include "kestrel/types.hpp"

namespace kestrel::simhw {

struct FcFailsafe {
  double hover_s = 2.0;       ///< level hover before the descent
  double descent_rate = 0.5;  ///< m/s
  /// The command `since` seconds into the failsafe, base_link at `height`
  /// above the ground under it (gear_height when resting on its gear).
  AttitudeCommand command(double since, double height, double gear_height) const {
    AttitudeCommand c;
    c.roll = c.pitch = c.yaw_rate = 0.0;
    c.climb_rate = since < hover_s ? 0.0 : -descent_rate;
    c.armed = height > gear_height + 0.05;
    return c;
  }
};

}  // namespace kestrel::simhw
