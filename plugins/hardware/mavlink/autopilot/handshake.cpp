#include "handshake.hpp"

namespace kestrel::mavlink {
namespace {

const char* result_name(uint8_t r) {
  switch (r) {
    case 0: return "MAV_RESULT_ACCEPTED";
    case 1: return "MAV_RESULT_TEMPORARILY_REJECTED";
    case 2: return "MAV_RESULT_DENIED";
    case 3: return "MAV_RESULT_UNSUPPORTED";
    case 4: return "MAV_RESULT_FAILED";
    case 5: return "MAV_RESULT_IN_PROGRESS";
    case 6: return "MAV_RESULT_CANCELLED";
    default: return "MAV_RESULT_?";
  }
}
constexpr uint8_t kAccepted = 0, kInProgress = 5;

}  // namespace

const char* Handshake::to_string(Phase p) {
  switch (p) {
    case Phase::Idle: return "idle";
    case Phase::Preroll: return "streaming setpoints";
    case Phase::SetMode: return "asking for the guided mode";
    case Phase::Arm: return "arming";
    case Phase::InControl: return "in control";
    case Phase::Disarm: return "disarming";
    case Phase::Done: return "disarmed";
    case Phase::Yielded: return "yielded";
    case Phase::Failed: return "failed";
  }
  return "?";
}

void Handshake::enter(Phase p, double now) {
  phase_ = p;
  since_ = now;
  sent_ = -1e9;
  confirmation_ = 0;
  refused_.clear();
}

void Handshake::fail(const std::string& why) {
  phase_ = Phase::Failed;
  reason_ = why;
}

void Handshake::yield(const std::string& why) {
  if (phase_ == Phase::Failed || phase_ == Phase::Yielded || phase_ == Phase::Done) return;
  phase_ = Phase::Yielded;
  reason_ = why;
}

std::optional<CommandLong> Handshake::command_for(Phase p) const {
  CommandLong c;
  c.confirmation = confirmation_;
  switch (p) {
    case Phase::SetMode:
      c.command = kCmdDoSetMode;
      c.param[0] = kModeFlagCustomModeEnabled;
      d_.guided_params(c.param[1], c.param[2]);
      return c;
    case Phase::Arm:
    case Phase::Disarm:
      c.command = kCmdComponentArmDisarm;
      c.param[0] = p == Phase::Arm ? 1.0f : 0.0f;
      return c;
    default: return std::nullopt;
  }
}

std::optional<CommandLong> Handshake::step(double now, bool want_armed, const HeartbeatState& hb) {
  switch (phase_) {
    case Phase::Idle:
      if (!want_armed || !hb.seen) return std::nullopt;
      if (hb.armed) {
        fail(std::string("the autopilot is armed already (") + d_.mode_name(hb.custom_mode) +
             "): Kestrel takes the vehicle from the ground, disarmed");
        return std::nullopt;
      }
      enter(Phase::Preroll, now);
      return std::nullopt;
    case Phase::Preroll:
      if (now - since_ >= c_.preroll) enter(Phase::SetMode, now);
      return std::nullopt;
    case Phase::SetMode:
      if (d_.is_guided(hb.custom_mode)) {
        enter(Phase::Arm, now);
        break;  // ask for the arming at once
      }
      break;
    case Phase::Arm:
      if (!d_.is_guided(hb.custom_mode)) {
        fail(std::string("the autopilot left ") + d_.guided_name() + " for " + d_.mode_name(hb.custom_mode) +
             " while arming");
        return std::nullopt;
      }
      if (hb.armed) {
        enter(Phase::InControl, now);
        return std::nullopt;
      }
      break;
    case Phase::InControl:
      if (!hb.armed) {
        yield("the autopilot disarmed in " + d_.mode_name(hb.custom_mode) + " (its land detector, a kill switch or the pilot)");
        return std::nullopt;
      }
      if (!d_.is_guided(hb.custom_mode)) {
        yield(std::string("the autopilot left ") + d_.guided_name() + " for " + d_.mode_name(hb.custom_mode) +
              " (the pilot's switch or its own failsafe)");
        return std::nullopt;
      }
      if (!want_armed) enter(Phase::Disarm, now);
      else return std::nullopt;
      break;
    case Phase::Disarm:
      if (!hb.armed) {
        enter(Phase::Done, now);
        return std::nullopt;
      }
      break;
    case Phase::Done:
    case Phase::Yielded:
    case Phase::Failed: return std::nullopt;
  }
  // SetMode, Arm, Disarm: wait for the effect, repeating the command.
  if (now - since_ > c_.timeout) {
    fail(std::string("no ") + (phase_ == Phase::SetMode ? std::string(d_.guided_name()) + " mode" :
                                phase_ == Phase::Arm ? "arming" : "disarming") +
         " after " + std::to_string(static_cast<int>(c_.timeout)) + " s of asking the autopilot" +
         (refused_.empty() ? std::string() : " (" + refused_ + ")"));
    return std::nullopt;
  }
  if (now - sent_ < c_.retry) return std::nullopt;
  sent_ = now;
  auto c = command_for(phase_);
  if (confirmation_ < 255) ++confirmation_;
  return c;
}

void Handshake::ack(const CommandAck& a, double now, const std::string& said) {
  (void)now;
  const bool ours = (phase_ == Phase::SetMode && a.command == kCmdDoSetMode) ||
                    ((phase_ == Phase::Arm || phase_ == Phase::Disarm) && a.command == kCmdComponentArmDisarm);
  if (!ours || a.result == kAccepted || a.result == kInProgress) return;
  const std::string what = phase_ == Phase::SetMode ? std::string(d_.guided_name()) + " mode" :
                           phase_ == Phase::Arm     ? std::string("arming") : std::string("disarming");
  const std::string refusal = std::string(d_.name()) + " refused " + what + ": " + result_name(a.result) +
                              (said.empty() ? std::string() : "; it said: '" + said + "'");
  // On the ground a refused disarm is the autopilot's land detector not done
  // yet (ArduPilot refuses a MAVLink disarm until it says landed): asked
  // again until the timeout, whose message then carries the refusal.
  if (phase_ == Phase::Disarm) {
    refused_ = refusal;
    return;
  }
  fail(refusal);
}

}  // namespace kestrel::mavlink
