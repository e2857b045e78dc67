#include "flight_mode.hpp"

namespace kestrel {

// The names of logs, flight.jsonl's "mode" records and summary.json.
const char* to_string(FlightMode m) {
  switch (m) {
    case FlightMode::Standby: return "standby";
    case FlightMode::Mission: return "mission";
    case FlightMode::Land: return "land";
    case FlightMode::Hold: return "hold";
    case FlightMode::FailsafeLand: return "failsafe_land";
    case FlightMode::BlindDescent: return "blind_descent";
    case FlightMode::MissionOver: return "mission_over";
    case FlightMode::Disarmed: return "disarmed";
    case FlightMode::Pilot: return "pilot";
  }
  return "?";
}

const char* to_string(FlightEvent e) {
  switch (e) {
    case FlightEvent::Arm: return "arm";
    case FlightEvent::LandTask: return "land_task";
    case FlightEvent::MissionTask: return "mission_task";
    case FlightEvent::MissionEnd: return "mission_end";
    case FlightEvent::Hold: return "hold";
    case FlightEvent::Resume: return "resume";
    case FlightEvent::FailsafeLand: return "failsafe_land";
    case FlightEvent::EstimateLost: return "estimate_lost";
    case FlightEvent::Disarm: return "disarm";
    case FlightEvent::PilotTakeover: return "pilot_takeover";
  }
  return "?";
}

const FlightModeChange* FlightModeMachine::apply(double t, FlightEvent event, std::string cause) {
  const std::optional<FlightMode> to = next_mode(mode_, event);
  if (!to) return nullptr;
  changes_.push_back({t, mode_, *to, event, std::move(cause)});
  mode_ = *to;
  return &changes_.back();
}

}  // namespace kestrel
