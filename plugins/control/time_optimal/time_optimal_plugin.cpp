// Adapter: the time-optimal MPC core as the `control` slot plugin.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "kestrel/plugin.hpp"
#include "kestrel/slots/control.hpp"
#include "mpc.hpp"

namespace kestrel {
namespace {

using time_optimal::AxisLimits;
using time_optimal::MpcConfig;

ParamSchema time_optimal_schema() {
  const MpcConfig d;
  const AxisLimits& h = d.horizontal;
  const AxisLimits& z = d.vertical;
  return ParamSchema()
      .add_double("xy_v_max", h.v_max, "m/s", 0.01, 20.0, "horizontal velocity limit, per map axis, positive direction")
      .add_double("xy_v_min", h.v_min, "m/s", -20.0, -0.01, "horizontal velocity limit, per map axis, negative direction")
      .add_double("xy_a_max", h.a_max, "m/s^2", 0.01, 8.0, "horizontal acceleration limit, positive direction")
      .add_double("xy_a_min", h.a_min, "m/s^2", -8.0, -0.01, "horizontal acceleration limit, negative direction")
      .add_double("xy_j_max", h.j_max, "m/s^3", 0.01, 100.0, "horizontal jerk limit, positive direction")
      .add_double("xy_j_min", h.j_min, "m/s^3", -100.0, -0.01, "horizontal jerk limit, negative direction")
      .add_double("z_v_max", z.v_max, "m/s", 0.01, 10.0, "climb velocity limit (up)")
      .add_double("z_v_min", z.v_min, "m/s", -10.0, -0.01, "sink velocity limit (down, negative)")
      .add_double("z_a_max", z.a_max, "m/s^2", 0.01, 8.0, "vertical acceleration limit, up")
      .add_double("z_a_min", z.a_min, "m/s^2", -8.0, -0.01, "vertical acceleration limit, down (negative)")
      .add_double("z_j_max", z.j_max, "m/s^3", 0.01, 100.0, "vertical jerk limit, up")
      .add_double("z_j_min", z.j_min, "m/s^3", -100.0, -0.01, "vertical jerk limit, down (negative)")
      .add_double("yaw_rate_max", d.yaw.rate_max, "rad/s", 0.01, 5.0, "yaw rate limit (both directions)")
      .add_double("yaw_accel_max", d.yaw.accel_max, "rad/s^2", 0.01, 20.0, "yaw acceleration limit (both directions)")
      .add_double("control_period", d.control_period, "s", 0.002, 0.2, "MPC step: re-solve period (paper: 50 Hz)")
      .add_double("attitude_lag", d.attitude_lag, "s", 0.0, 1.0,
                  "low-level attitude time constant the command leads by (0: paper's plain first step)")
      .add_double("climb_lag", d.climb_lag, "s", 0.0, 1.0, "low-level climb-rate time constant the command leads by")
      .add_double("latency", d.latency, "s", 0.0, 1.0,
                  "age of the state estimate when its command acts: predicted forward with the commands sent since")
      .add_double("smoothing", d.smoothing, "s", 0.0, 1.0,
                  "time constant of the horizontal command's first-order smoothing (against estimate noise)")
      .add_double("hold_tolerance", d.hold_tolerance, "m", 0.0, 0.05,
                  "axis this close to the waypoint (and slower than this per s) is held, against micro-chatter")
      .add_double("gravity", d.gravity, "m/s^2", 9.7, 9.9, "g in theta = atan2(a_x, g), phi = atan2(a_y, g)")
      .add_enum("acceleration_source", d.acceleration_from_command ? "command" : "estimate", {"estimate", "command"},
                "start acceleration of each solve: the state estimate, or the previous command")
      .add_bool("synchronise", d.synchronise, "x, y, z arrive together (false: each axis time-optimal)")
      .add_bool("roll_positive_left", d.roll_positive_left,
                "positive roll accelerates to +y (left, FLU); false for the opposite sense");
}

class TimeOptimalPlugin final : public Controller {
 public:
  void configure(const Params& p, Context& ctx) override {
    MpcConfig c;
    c.horizontal = {p.get_double("xy_v_min"), p.get_double("xy_v_max"), p.get_double("xy_a_min"),
                    p.get_double("xy_a_max"), p.get_double("xy_j_min"), p.get_double("xy_j_max")};
    c.vertical = {p.get_double("z_v_min"), p.get_double("z_v_max"), p.get_double("z_a_min"),
                  p.get_double("z_a_max"), p.get_double("z_j_min"), p.get_double("z_j_max")};
    c.yaw = {p.get_double("yaw_rate_max"), p.get_double("yaw_accel_max")};
    c.control_period = p.get_double("control_period");
    c.attitude_lag = p.get_double("attitude_lag");
    c.climb_lag = p.get_double("climb_lag");
    c.latency = p.get_double("latency");
    c.smoothing = p.get_double("smoothing");
    c.hold_tolerance = p.get_double("hold_tolerance");
    c.gravity = p.get_double("gravity");
    c.acceleration_from_command = p.get_string("acceleration_source") == "command";
    c.synchronise = p.get_bool("synchronise");
    c.roll_positive_left = p.get_bool("roll_positive_left");
    mpc_ = std::make_unique<time_optimal::TimeOptimalMpc>(c);  // validates, throws with the field named
    ctx_ = &ctx;
  }

  void activate() override {
    if (mpc_) mpc_->reset();
  }

  AttitudeCommand step(const VehicleState& state, const Waypoint& goal, double t) override {
    AttitudeCommand cmd;
    cmd.t = t;
    if (!mpc_) return cmd;  // not configured: level hover (step never throws)
    if (!std::isfinite(t)) {  // the slot's contract: a non-finite input, a level hover
      cmd.t = 0.0;
      note_hover("non-finite time");
      mpc_->reset();
      return cmd;
    }
    if (!state.valid || !all_finite(state.orientation)) {
      note_hover("invalid vehicle state");
      mpc_->reset();
      return cmd;
    }
    time_optimal::MpcInput in;
    in.position = state.position;
    in.velocity = state.velocity;
    in.acceleration = state.acceleration;
    in.yaw = state.yaw();
    in.goal = goal.position;
    in.goal_yaw = goal.yaw;
    const time_optimal::MpcOutput out = mpc_->step(in);
    if (out.hover) {
      note_hover("non-finite input or unchecked trajectory");
      return cmd;
    }
    cmd.roll = out.roll;
    cmd.pitch = out.pitch;
    cmd.climb_rate = out.climb_rate;
    cmd.yaw_rate = out.yaw_rate;
    last_ = out;
    return cmd;
  }

  Json debug() const override {
    return Json{{"duration", last_.duration},
                {"accel_cmd", {last_.accel_cmd.x(), last_.accel_cmd.y(), last_.accel_cmd.z()}},
                {"unsynchronised", last_.unsynchronised}};
  }

  Json report() const override {
    if (!mpc_) return Json::object();
    return Json{{"hover_commands", mpc_->hover_count() + invalid_states_},
                {"check_failures", mpc_->check_failures()},
                {"unsynchronised_axis_solves", mpc_->unsynchronised_count()}};
  }

 private:
  void note_hover(const char* why) {
    if (why[0] == 'i') ++invalid_states_;
    // The first of a run of rejected inputs is worth a warning; the rest are noise.
    if (!hovering_) ctx_->log(LogLevel::Warn, std::string("time_optimal: level hover: ") + why);
    hovering_ = true;
  }

  std::unique_ptr<time_optimal::TimeOptimalMpc> mpc_;
  Context* ctx_ = nullptr;
  time_optimal::MpcOutput last_;
  long invalid_states_ = 0;
  bool hovering_ = false;
};

}  // namespace
}  // namespace kestrel

KESTREL_PLUGIN(control, time_optimal, "1.0.0",
               "Analytic time-optimal jerk-limited MPC (Beul & Behnke), axes synchronised, 50 Hz", kestrel::TimeOptimalPlugin,
               kestrel::time_optimal_schema)
