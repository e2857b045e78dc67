// The flight loop and a vehicle's flight controller (issue 25): what the
// hardware's FlightControllerStatus asks of the executive. Simulated
// hardware reports none, and none of this runs.
//   - its hand-over failed before the vehicle was ours: the flight ends, on the ground;
//   - its link is down: the supervisor's autopilot_link fault (land);
//   - a pilot's switch or the autopilot's own failsafe took it: the executive
//     yields at once and for good (FlightMode::Pilot), and says so;
//   - its battery is low: land where it is.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "flight_loop.hpp"
#include "flight_records.hpp"

namespace kestrel {

void FlightLoop::follow_flight_controller(double t) {
  fc_ = p_.hardware->flight_controller();
  if (!fc_.reported) return;
  auto say = [&](LogLevel level, const std::string& source, const std::string& msg) {
    std::cerr << "\nkestrel: t=" << std::fixed << std::setprecision(2) << t << " " << msg << "\n";
    record_log(rec_, t, to_string(level), source, msg);
    observe([&](FlightObserver& o) { o.on_event(t, level, source, msg); });  // operator console
  };
  // The status itself, when it changes: the recording shows the hand-over.
  // Compared field by field: no string is built on the loop's thread per step.
  const bool changed = !fc_logged_ || fc_logged_->phase != fc_.phase || fc_logged_->mode != fc_.mode ||
                       fc_logged_->armed != fc_.armed || fc_logged_->link_ok != fc_.link_ok ||
                       fc_logged_->battery_low != fc_.battery_low;
  if (rec_ && changed) {
    fc_logged_ = fc_;
    rec_->write_record(kFlightControllerRecord, t,
                       {fc_.armed ? 1.0 : 0.0, fc_.in_control ? 1.0 : 0.0, fc_.link_ok ? 1.0 : 0.0, fc_.battery_voltage,
                        fc_.battery_remaining, fc_.clock_offset},
                       {fc_.phase, fc_.mode, fc_.reason});
  }
  if (fc_.in_control) fc_was_in_control_ = true;
  if (!fc_.error.empty() && fc_end_.empty() && !fc_was_in_control_) {
    fc_end_ = "flight controller: " + fc_.error;
    say(LogLevel::Error, "hardware", fc_end_ + ": the flight ends on the ground");
  }
  if (!fc_.link_ok) sup_.raise(t, Fault::AutopilotLink, fc_.reason);
  else sup_.clear(Fault::AutopilotLink);
  if (fc_.yielded && modes_.mode() != FlightMode::Pilot && modes_.mode() != FlightMode::Disarmed) {
    fire(t, FlightEvent::PilotTakeover, fc_.reason);
    stop_following(t);
    if (fc_end_.empty()) fc_end_ = "pilot took over: " + fc_.reason;
    say(LogLevel::Error, "hardware", "the executive yields the vehicle: " + fc_.reason);
  }
  if (fc_.battery_low && !fc_battery_land_ && modes_.mode() != FlightMode::Pilot) {
    fc_battery_land_ = true;
    std::ostringstream why;
    why << std::setprecision(3) << "battery low (" << fc_.battery_voltage << " V, " << fc_.battery_remaining * 100
        << " %): landing";
    sup_.request_land(t, why.str());
    mission_.land_now();
    say(LogLevel::Warn, "supervisor", why.str());
  }
}

bool FlightLoop::flight_controller_ends(double t) const {
  (void)t;
  if (!fc_.reported) return false;
  if (!fc_.error.empty() && !fc_was_in_control_) return true;
  // The pilot has it: the executive records on until the vehicle is down and
  // disarmed, or a signal says stop.
  return modes_.mode() == FlightMode::Pilot && (!fc_.armed || stop_requested_);
}

}  // namespace kestrel
