// The control slot's cases (kestrel/slots/control.hpp): a non-finite input
// gives a level hover, outputs are finite and within the limits the plugin
// declares, a vehicle at its goal hovers.
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "cases.hpp"
#include "kestrel/slots/control.hpp"

namespace kestrel::testing {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

AttitudeCommand step_no_throw(Controller& c, const VehicleState& s, const Waypoint& g, double t, const std::string& what) {
  try {
    return c.step(s, g, t);
  } catch (const std::exception& e) {
    fail(what + ": step() threw " + std::string(e.what()) + " (the contract: never throws)");
  }
}

void require_level_hover(const AttitudeCommand& c, const std::string& what) {
  require(c.roll == 0.0 && c.pitch == 0.0 && c.climb_rate == 0.0 && c.yaw_rate == 0.0,
          what + ": not a level hover (roll " + std::to_string(c.roll) + ", pitch " + std::to_string(c.pitch) +
              ", climb " + std::to_string(c.climb_rate) + ", yaw rate " + std::to_string(c.yaw_rate) + ")");
}

std::string nan_input(ConformanceSubject& s) {
  auto c = s.make<Controller>();
  Waypoint g;
  g.position = Vec3(2, 1, 2);
  step_no_throw(*c, resting_state(Vec3(0, 0, 1), 0.0), g, 0.0, "a good step");
  VehicleState a = resting_state(Vec3(kNaN, 0, 1), 0.02);
  require_level_hover(step_no_throw(*c, a, g, 0.02, "a NaN position"), "a NaN position");
  VehicleState b = resting_state(Vec3(0, 0, 1), 0.04);
  b.velocity.z() = kNaN;
  require_level_hover(step_no_throw(*c, b, g, 0.04, "a NaN velocity"), "a NaN velocity");
  VehicleState q = resting_state(Vec3(0, 0, 1), 0.06);
  q.orientation.w() = kNaN;
  require_level_hover(step_no_throw(*c, q, g, 0.06, "a NaN orientation"), "a NaN orientation");
  Waypoint bad = g;
  bad.position.y() = kNaN;
  require_level_hover(step_no_throw(*c, resting_state(Vec3(0, 0, 1), 0.08), bad, 0.08, "a NaN goal"), "a NaN goal");
  require_level_hover(step_no_throw(*c, resting_state(Vec3(0, 0, 1), 0.1), g, kNaN, "a NaN time"), "a NaN time");
  return "";
}

// The limit the plugin declares under the slot's conventional key, if any.
std::optional<double> limit(ConformanceSubject& s, const Params& p, const char* key) {
  const ParamSpec* spec = s.schema().find(key);
  if (!spec || spec->type != ParamType::Double) return std::nullopt;
  return p.get_double(key);
}

std::string within_limits(ConformanceSubject& s) {
  const Params p = s.params();
  auto c = s.make<Controller>(p);
  const auto yaw_rate = limit(s, p, "yaw_rate_max");
  const auto tilt = limit(s, p, "max_tilt");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double t = 0;
  double worst_tilt = 0;
  Waypoint g;
  for (int k = 0; k < 400; ++k, t += 0.02) {
    // Goals jump every 40 steps, up to 10 m away and 3 rad of yaw: the
    // controller is driven to its limits.
    if (k % 40 == 0) {
      g.position = Vec3(10 * u(rng), 10 * u(rng), 2 + 5 * u(rng));
      g.yaw = 3 * u(rng);
    }
    VehicleState st = resting_state(Vec3(u(rng), u(rng), 2 + u(rng)), t);
    st.velocity = Vec3(2 * u(rng), 2 * u(rng), u(rng));
    st.orientation = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3::UnitZ()));
    const AttitudeCommand a = step_no_throw(*c, st, g, t, "a random state");
    const std::string at = "step " + std::to_string(k) + ": ";
    require(std::isfinite(a.roll) && std::isfinite(a.pitch) && std::isfinite(a.climb_rate) && std::isfinite(a.yaw_rate),
            at + "a non-finite command");
    require(std::abs(a.roll) < M_PI / 2 && std::abs(a.pitch) < M_PI / 2, at + "tilt beyond 90 deg");
    worst_tilt = std::max({worst_tilt, std::abs(a.roll), std::abs(a.pitch)});
    if (yaw_rate) require(std::abs(a.yaw_rate) <= *yaw_rate + 1e-9, at + "yaw rate " + std::to_string(a.yaw_rate) + " beyond yaw_rate_max");
    if (tilt) require(std::max(std::abs(a.roll), std::abs(a.pitch)) <= *tilt + 1e-9, at + "tilt beyond max_tilt");
  }
  std::ostringstream m;
  m << "400 steps, tilt up to " << worst_tilt * 180 / M_PI << " deg; limits checked:" << (yaw_rate ? " yaw_rate_max" : "")
    << (tilt ? " max_tilt" : "");
  return m.str();
}

std::string at_goal_hovers(ConformanceSubject& s) {
  auto c = s.make<Controller>();
  Waypoint g;
  g.position = Vec3(1, 2, 3);
  AttitudeCommand a;
  for (int k = 0; k < 100; ++k) a = step_no_throw(*c, resting_state(g.position, 0.02 * k), g, 0.02 * k, "at the goal");
  std::ostringstream m;
  m << "roll " << a.roll << ", pitch " << a.pitch << ", climb " << a.climb_rate << ", yaw rate " << a.yaw_rate;
  require(std::abs(a.roll) <= 0.01 && std::abs(a.pitch) <= 0.01 && std::abs(a.climb_rate) <= 0.02 &&
              std::abs(a.yaw_rate) <= 0.01,
          "at rest at its goal for 2 s the vehicle is commanded " + m.str());
  return m.str();
}

}  // namespace

void add_control_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"control.nan_input.level_hover",
                 "a non-finite state, goal or time: no exception, a level hover (all zero)", true, nan_input});
  out.push_back({"control.output.within_limits",
                 "commands are finite, under 90 deg of tilt and within yaw_rate_max and max_tilt where declared", true, within_limits});
  out.push_back({"control.at_goal.hovers", "at rest at its goal: a level hover (0.01 rad, 0.02 m/s)", true,
                 at_goal_hovers});
}

}  // namespace kestrel::testing
