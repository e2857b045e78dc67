#include "dialect.hpp"

#include <stdexcept>

namespace kestrel::mavlink {
namespace {

constexpr uint32_t kPx4Offboard = 6;
constexpr uint32_t kPx4Auto = 4, kPx4AutoLand = 6;
constexpr uint32_t kCopterGuidedNoGps = 20, kCopterLand = 9;

uint32_t px4_main(uint32_t custom_mode) { return (custom_mode >> 16) & 0xFF; }
uint32_t px4_sub(uint32_t custom_mode) { return (custom_mode >> 24) & 0xFF; }

}  // namespace

Dialect Dialect::of_heartbeat(uint8_t mav_autopilot) {
  if (mav_autopilot == kMavAutopilotPx4) return {Autopilot::Px4};
  if (mav_autopilot == kMavAutopilotArdupilot) return {Autopilot::ArduPilot};
  throw std::runtime_error("the autopilot's heartbeat names MAV_AUTOPILOT " + std::to_string(mav_autopilot) +
                           ": Kestrel flies PX4 (12) and ArduPilot (3); set the mavlink plugin's `autopilot`");
}

Dialect Dialect::named(const std::string& name) {
  if (name == "px4") return {Autopilot::Px4};
  if (name == "ardupilot") return {Autopilot::ArduPilot};
  throw std::invalid_argument("autopilot '" + name + "': want px4 or ardupilot");
}

bool Dialect::is_guided(uint32_t custom_mode) const {
  return autopilot == Autopilot::Px4 ? px4_main(custom_mode) == kPx4Offboard : custom_mode == kCopterGuidedNoGps;
}

void Dialect::guided_params(float& p2, float& p3) const {
  p2 = static_cast<float>(autopilot == Autopilot::Px4 ? kPx4Offboard : kCopterGuidedNoGps);
  p3 = 0;
}

void Dialect::land_params(float& p2, float& p3) const {
  if (autopilot == Autopilot::Px4) {
    p2 = kPx4Auto;
    p3 = kPx4AutoLand;
  } else {
    p2 = kCopterLand;
    p3 = 0;
  }
}

std::string Dialect::mode_name(uint32_t m) const {
  if (autopilot == Autopilot::Px4) {
    static const char* main[] = {"?", "MANUAL", "ALTCTL", "POSCTL", "AUTO", "ACRO", "OFFBOARD", "STABILIZED", "RATTITUDE"};
    static const char* sub[] = {"?", "READY", "TAKEOFF", "LOITER", "MISSION", "RTL", "LAND", "?", "FOLLOW", "PRECLAND"};
    const uint32_t a = px4_main(m), b = px4_sub(m);
    std::string s = a < 9 ? main[a] : "main mode " + std::to_string(a);
    if (a == kPx4Auto) s += std::string(".") + (b < 10 ? sub[b] : std::to_string(b).c_str());
    return s;
  }
  switch (m) {
    case 0: return "STABILIZE";
    case 2: return "ALT_HOLD";
    case 3: return "AUTO";
    case 4: return "GUIDED";
    case 5: return "LOITER";
    case 6: return "RTL";
    case 9: return "LAND";
    case 16: return "POSHOLD";
    case 17: return "BRAKE";
    case 20: return "GUIDED_NOGPS";
    default: return "mode " + std::to_string(m);
  }
}

}  // namespace kestrel::mavlink
