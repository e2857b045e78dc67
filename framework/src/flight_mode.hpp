#pragma once
// The flight loop's modes and every transition between them, as one table
// (kFlightTransitions) that can be read against docs/architecture.md.
//
// The supervisor keeps its own escalation ladder (nominal, hold, land,
// disarm: supervisor.hpp); the flight mode is what the loop flies. It is
// changed only by events: the supervisor's changes, the mission's intents
// (its land task, its end), the arming of the watchdogs and the estimate
// coming loose. An event the table has no row for is refused and changes
// nothing: the loop fires events where they happen and lets the table
// decide, so no combination of flags can put the loop in a mode the table
// does not have.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kestrel {

enum class FlightMode : uint8_t {
  Standby,       ///< on the ground, the supervisor not armed yet (waiting for a valid state)
  Mission,       ///< the mission's tasks: take-off, goto, hover, rotate
  Land,          ///< the mission's land task (also the operator's or a signal's land while nominal)
  Hold,          ///< the supervisor holds where the fault began
  FailsafeLand,  ///< the supervisor lands (over a clear spot, landing_spot.hpp)
  BlindDescent,  ///< the estimate came loose: braked and descended on the commands alone (blind_descent.hpp)
  MissionOver,   ///< every task ran (or one failed): hovering at the last waypoint, or on the ground after the land task
  Disarmed,      ///< the supervisor cut the motors (landed, or land_timeout_action: terminate); the flight ends
  Pilot,         ///< a pilot or the autopilot took the vehicle (FlightControllerStatus::yielded): the executive only watches
};

enum class FlightEvent : uint8_t {
  Arm,           ///< the supervisor's watchdogs armed: the mission may start
  LandTask,      ///< the mission's intent became its land task
  MissionTask,   ///< the mission's intent left its land task for another (an operator goal while landing)
  MissionEnd,    ///< the mission has no task left, or one failed
  Hold,          ///< the supervisor went to hold
  Resume,        ///< the supervisor's faults cleared: back to nominal
  FailsafeLand,  ///< the supervisor went to land
  EstimateLost,  ///< the estimate stopped or stopped following the commands (estimator_stale, estimate_unresponsive)
  Disarm,        ///< the supervisor disarmed
  PilotTakeover, ///< the flight controller says someone else flies the vehicle now
};

const char* to_string(FlightMode m);
const char* to_string(FlightEvent e);

struct FlightTransition {
  FlightMode from;
  FlightEvent event;
  FlightMode to;
};

// Every transition there is. Grouped by the mode it leaves.
inline constexpr FlightTransition kFlightTransitions[] = {
    // Arming can come together with a fault or a land request (a signal, max_time) in one step.
    {FlightMode::Standby, FlightEvent::Arm, FlightMode::Mission},
    {FlightMode::Standby, FlightEvent::Hold, FlightMode::Hold},
    {FlightMode::Standby, FlightEvent::FailsafeLand, FlightMode::FailsafeLand},

    {FlightMode::Mission, FlightEvent::LandTask, FlightMode::Land},
    {FlightMode::Mission, FlightEvent::MissionEnd, FlightMode::MissionOver},
    {FlightMode::Mission, FlightEvent::Hold, FlightMode::Hold},
    {FlightMode::Mission, FlightEvent::FailsafeLand, FlightMode::FailsafeLand},
    // The supervisor sees a loose estimate at its next step (10 Hz); the
    // controller (50 Hz) stops trusting it at once.
    {FlightMode::Mission, FlightEvent::EstimateLost, FlightMode::BlindDescent},

    {FlightMode::Land, FlightEvent::MissionTask, FlightMode::Mission},
    {FlightMode::Land, FlightEvent::MissionEnd, FlightMode::MissionOver},
    {FlightMode::Land, FlightEvent::Hold, FlightMode::Hold},
    {FlightMode::Land, FlightEvent::FailsafeLand, FlightMode::FailsafeLand},
    {FlightMode::Land, FlightEvent::EstimateLost, FlightMode::BlindDescent},

    // Resumed, the mission goes on where it was: a mission that was over
    // before the hold ends again at once (Mission -> MissionOver).
    {FlightMode::Hold, FlightEvent::Resume, FlightMode::Mission},
    {FlightMode::Hold, FlightEvent::FailsafeLand, FlightMode::FailsafeLand},
    {FlightMode::Hold, FlightEvent::EstimateLost, FlightMode::BlindDescent},

    {FlightMode::FailsafeLand, FlightEvent::EstimateLost, FlightMode::BlindDescent},
    {FlightMode::FailsafeLand, FlightEvent::Disarm, FlightMode::Disarmed},

    // Already descending on the commands alone: the supervisor's later land changes nothing.
    {FlightMode::BlindDescent, FlightEvent::Disarm, FlightMode::Disarmed},

    // A failed mission asks the supervisor to land.
    {FlightMode::MissionOver, FlightEvent::Hold, FlightMode::Hold},
    {FlightMode::MissionOver, FlightEvent::FailsafeLand, FlightMode::FailsafeLand},
    {FlightMode::MissionOver, FlightEvent::EstimateLost, FlightMode::BlindDescent},
    // Disarmed has no way out.

    // A pilot's switch (or the autopilot's own failsafe) takes the vehicle
    // from any mode that flies it, at once; Pilot has no way out: the
    // executive never takes a vehicle back in the air.
    {FlightMode::Standby, FlightEvent::PilotTakeover, FlightMode::Pilot},
    {FlightMode::Mission, FlightEvent::PilotTakeover, FlightMode::Pilot},
    {FlightMode::Land, FlightEvent::PilotTakeover, FlightMode::Pilot},
    {FlightMode::Hold, FlightEvent::PilotTakeover, FlightMode::Pilot},
    {FlightMode::FailsafeLand, FlightEvent::PilotTakeover, FlightMode::Pilot},
    {FlightMode::BlindDescent, FlightEvent::PilotTakeover, FlightMode::Pilot},
    {FlightMode::MissionOver, FlightEvent::PilotTakeover, FlightMode::Pilot},
};

/// The mode `event` leads to from `from`, or nullopt when the table refuses it.
constexpr std::optional<FlightMode> next_mode(FlightMode from, FlightEvent event) {
  for (const FlightTransition& tr : kFlightTransitions)
    if (tr.from == from && tr.event == event) return tr.to;
  return std::nullopt;
}

/// The supervisor lets the mission fly (its mode is nominal): plans are made
/// and flown, the operator's goals are taken.
constexpr bool nominal(FlightMode m) {
  return m == FlightMode::Standby || m == FlightMode::Mission || m == FlightMode::Land || m == FlightMode::MissionOver;
}

/// The supervisor's landing, flown by the controller or blind.
constexpr bool failsafe_landing(FlightMode m) { return m == FlightMode::FailsafeLand || m == FlightMode::BlindDescent; }

struct FlightModeChange {
  double t = 0;
  FlightMode from = FlightMode::Standby, to = FlightMode::Standby;
  FlightEvent event = FlightEvent::Arm;
  std::string cause;
};

/// The current mode and the changes so far (for the log and summary.json).
class FlightModeMachine {
 public:
  FlightMode mode() const { return mode_; }
  /// Applies `event` at t: the change it made, or nullptr when the table
  /// refuses it (the mode stays). The pointer is valid until the next apply.
  const FlightModeChange* apply(double t, FlightEvent event, std::string cause);
  const std::vector<FlightModeChange>& changes() const { return changes_; }

 private:
  FlightMode mode_ = FlightMode::Standby;
  std::vector<FlightModeChange> changes_;
};

}  // namespace kestrel
