#pragma once
// Taking the vehicle from the ground into the autopilot's guided mode, armed,
// and giving it back: the sequence every companion computer runs, as a state
// machine stepped once per control step (no blocking, no thread):
//
//   Idle --wanted armed--> Preroll --(setpoints streamed preroll s)--> SetMode
//        --(heartbeat shows the guided mode)--> Arm --(heartbeat armed)-->
//   InControl --(wanted disarmed)--> Disarm --(heartbeat disarmed)--> Done
//
// PX4 refuses OFFBOARD before setpoints have streamed: the preroll. Each
// command is repeated every `retry` s (an answer can be lost on a radio)
// until the heartbeat shows its effect; a refusal (COMMAND_ACK other than
// accepted or in progress) or `timeout` s without the effect fails the
// handshake with the autopilot's own last STATUSTEXT in the message; only a
// refused disarm is asked again (the autopilot's land detector may lag the
// touchdown) until the timeout. Once in
// control, the autopilot leaving the guided mode or disarming is the pilot's
// (or the autopilot's own failsafe's) decision: the machine yields.
#include <optional>
#include <string>

#include "dialect.hpp"
#include "messages.hpp"

namespace kestrel::mavlink {

struct HeartbeatState {
  bool seen = false;
  bool armed = false;
  uint32_t custom_mode = 0;
};

class Handshake {
 public:
  enum class Phase { Idle, Preroll, SetMode, Arm, InControl, Disarm, Done, Yielded, Failed };
  struct Config {
    double preroll = 1.0;  ///< s of setpoints before asking for the guided mode
    double retry = 0.5;    ///< s between repeats of an unanswered command
    double timeout = 5.0;  ///< s for each step's effect to show
  };
  Handshake(Dialect d, Config c) : d_(d), c_(c) {}

  /// One step at host time `now` (s): the command to send now, if any.
  std::optional<CommandLong> step(double now, bool want_armed, const HeartbeatState& hb);
  /// An answer to one of our commands; `said` is the autopilot's last STATUSTEXT.
  void ack(const CommandAck& a, double now, const std::string& said);
  /// Someone else took the vehicle (an RC switch the plugin watches).
  void yield(const std::string& why);

  Phase phase() const { return phase_; }
  bool in_control() const { return phase_ == Phase::InControl; }
  /// Why it failed or yielded.
  const std::string& reason() const { return reason_; }
  const Dialect& dialect() const { return d_; }
  static const char* to_string(Phase p);

 private:
  void enter(Phase p, double now);
  std::optional<CommandLong> command_for(Phase p) const;
  void fail(const std::string& why);
  Dialect d_;
  Config c_;
  Phase phase_ = Phase::Idle;
  double since_ = 0, sent_ = -1e9;
  uint8_t confirmation_ = 0;
  std::string reason_;
  std::string refused_;  ///< the last refusal of a command still repeated (the disarm)
};

}  // namespace kestrel::mavlink
