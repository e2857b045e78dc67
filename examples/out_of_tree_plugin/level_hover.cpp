// The worked example of docs/writing-a-plugin.md: a controller that flies to
// the waypoint with a proportional-derivative law and the paper's tilt mapping
// (pitch = atan2(a_x, g), roll = atan2(a_y, g) in the heading frame).
#include <algorithm>
#include <cmath>

#include <kestrel/slots/control.hpp>

namespace {

class LevelHover final : public kestrel::Controller {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    kp_ = p.get_double("kp");
    kd_ = p.get_double("kd");
    max_tilt_ = p.get_double("max_tilt");
    ctx.log(kestrel::LogLevel::Info, "level_hover configured");
  }

  kestrel::AttitudeCommand step(const kestrel::VehicleState& s, const kestrel::Waypoint& w, double t) override {
    kestrel::AttitudeCommand cmd;
    cmd.t = t;
    // The slot's contract: a non-finite input gives a level hover (all zero).
    if (!std::isfinite(t) || !s.position.allFinite() || !s.velocity.allFinite() || !kestrel::all_finite(s.orientation) ||
        !w.position.allFinite() || !std::isfinite(w.yaw)) {
      cmd.t = std::isfinite(t) ? t : 0.0;
      return cmd;
    }
    const kestrel::Vec3 a = kp_ * (w.position - s.position) - kd_ * s.velocity;
    const double yaw = s.yaw(), c = std::cos(yaw), sn = std::sin(yaw);
    cmd.pitch = std::clamp(std::atan2(c * a.x() + sn * a.y(), 9.81), -max_tilt_, max_tilt_);
    cmd.roll = std::clamp(std::atan2(-sn * a.x() + c * a.y(), 9.81), -max_tilt_, max_tilt_);
    cmd.climb_rate = std::clamp(w.position.z() - s.position.z(), -1.0, 1.0);
    cmd.yaw_rate = std::clamp(std::remainder(w.yaw - yaw, 2 * M_PI), -0.5, 0.5);
    return cmd;
  }

 private:
  double kp_ = 1, kd_ = 1.6, max_tilt_ = 0.3;
};

kestrel::ParamSchema schema() {
  return kestrel::ParamSchema()
      .add_double("kp", 1.0, "1/s^2", 0.0, 20.0, "position gain")
      .add_double("kd", 1.6, "1/s", 0.0, 20.0, "velocity gain")
      .add_double("max_tilt", 0.3, "rad", 0.05, 0.6, "roll and pitch limit");
}

}  // namespace

KESTREL_PLUGIN(control, level_hover, "1.0.0", "Worked example: PD controller with tilt mapping", LevelHover, schema)
