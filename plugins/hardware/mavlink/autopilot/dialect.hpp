#pragma once
// What differs between PX4 and ArduPilot for a companion computer that flies
// attitude setpoints: the mode that takes them, how that mode is asked for
// and recognised, and the mode the autopilot lands in by itself.
//   PX4: OFFBOARD, custom main mode 6 (custom_mode = main << 16 | sub << 24);
//        it refuses OFFBOARD until setpoints have streamed for a while.
//   ArduPilot (Copter): GUIDED_NOGPS, mode 20: attitude targets without a
//        position estimate of its own (GNSS-denied). Its SET_ATTITUDE_TARGET
//        thrust means thrust only with GUID_OPTIONS bit 3 set (docs/vehicle.md),
//        and it takes the body rates all three or none: a mask that ignores
//        some of them is refused (ArduCopter's GCS_Mavlink.cpp), so the yaw
//        goes in the quaternion alone.
#include <cstdint>
#include <string>

namespace kestrel::mavlink {

enum class Autopilot { Px4, ArduPilot };

// MAVLink ids (common.xml) the handshake uses.
inline constexpr uint8_t kMavAutopilotArdupilot = 3, kMavAutopilotPx4 = 12;
inline constexpr uint8_t kModeFlagCustomModeEnabled = 1, kModeFlagSafetyArmed = 128;
// ATTITUDE_TARGET_TYPEMASK: the body rates' ignore bits.
inline constexpr uint8_t kIgnoreRollPitchRate = 0x03, kIgnoreYawRate = 0x04, kIgnoreAllRates = 0x07;
inline constexpr uint16_t kCmdDoSetMode = 176, kCmdComponentArmDisarm = 400, kCmdSetMessageInterval = 511;

struct Dialect {
  Autopilot autopilot = Autopilot::Px4;
  /// The MAV_AUTOPILOT of a heartbeat; throws std::runtime_error for one Kestrel cannot fly.
  static Dialect of_heartbeat(uint8_t mav_autopilot);
  /// "px4" or "ardupilot"; throws std::invalid_argument otherwise.
  static Dialect named(const std::string& name);

  const char* name() const { return autopilot == Autopilot::Px4 ? "PX4" : "ArduPilot"; }
  /// The mode that takes attitude setpoints, by the autopilot's own name.
  const char* guided_name() const { return autopilot == Autopilot::Px4 ? "OFFBOARD" : "GUIDED_NOGPS"; }
  /// A heartbeat's custom_mode is that mode.
  bool is_guided(uint32_t custom_mode) const;
  /// SET_ATTITUDE_TARGET's type_mask (bits set: ignored): PX4 takes the yaw
  /// rate with the attitude (roll and pitch rates ignored, 0x03); ArduPilot
  /// ignores all three rates (0x07) and follows the quaternion's yaw.
  uint8_t attitude_type_mask() const { return autopilot == Autopilot::Px4 ? kIgnoreRollPitchRate : kIgnoreAllRates; }
  bool takes_yaw_rate() const { return !(attitude_type_mask() & kIgnoreYawRate); }
  /// DO_SET_MODE's param2 and param3 for the guided mode and for the autopilot's own landing.
  void guided_params(float& p2, float& p3) const;
  void land_params(float& p2, float& p3) const;
  /// A heartbeat's custom_mode by name ("POSCTL", "LOITER", ...), for messages.
  std::string mode_name(uint32_t custom_mode) const;
};

}  // namespace kestrel::mavlink
