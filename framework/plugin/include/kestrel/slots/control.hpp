#pragma once
#include "kestrel/plugin.hpp"

namespace kestrel {

/// Slot `control`: MAV controller (paper 3.H). Turns state and waypoint into
/// roll, pitch, climb rate and yaw rate at the control rate.
class KESTREL_API Controller : public Plugin {
 public:
  ~Controller() override;
  /// One control step. Never throws; a non-finite input (state, goal or t)
  /// yields a level hover command (all zero). Commands stay within the limits
  /// the plugin declares under the conventional keys `yaw_rate_max` and
  /// `max_tilt`; at rest at its goal the vehicle is commanded a level hover.
  virtual AttitudeCommand step(const VehicleState& state, const Waypoint& goal, double t) = 0;
  /// The controller's own prediction of where it goes (for logs), optional.
  virtual Json debug() const { return Json::object(); }
};

}  // namespace kestrel
