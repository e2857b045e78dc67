#include "jerk_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace kestrel::time_optimal {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void AxisLimits::validate(const std::string& what) const {
  // Every solve validates its limits: the common all-good case costs six compares.
  // (Written so that NaN fails: every comparison with it is false.)
  if (v_min < 0.0 && v_max > 0.0 && a_min < 0.0 && a_max > 0.0 && j_min < 0.0 && j_max > 0.0 && v_min > -kInf &&
      v_max < kInf && a_min > -kInf && a_max < kInf && j_min > -kInf && j_max < kInf)
    return;
  auto need = [&](double x, bool positive, const char* name) {
    if (!std::isfinite(x) || (positive ? !(x > 0.0) : !(x < 0.0)))
      throw std::invalid_argument(what + ": " + name + " must be finite and " + (positive ? "> 0" : "< 0") +
                                  ", got " + std::to_string(x));
  };
  need(v_min, false, "v_min");
  need(v_max, true, "v_max");
  need(a_min, false, "a_min");
  need(a_max, true, "a_max");
  need(j_min, false, "j_min");
  need(j_max, true, "j_max");
}

void JerkProfile::throw_invalid_phase(double duration, double jerk) const {
  const bool valid = duration >= 0.0 && duration < kInf && std::abs(jerk) < kInf;
  if (valid && n_ == kMaxPhases) throw std::logic_error("JerkProfile: more than kMaxPhases phases");
  throw std::logic_error("JerkProfile: invalid phase (duration " + std::to_string(duration) + ", jerk " +
                         std::to_string(jerk) + ")");
}

void JerkProfile::append(const JerkProfile& other) {
  for (int i = 0; i < other.n_; ++i) append(other.phases_[i].duration, other.phases_[i].jerk, other.phases_[i].to_zero_accel);
}

AxisState JerkProfile::at(double t) const {
  AxisState s = start_;
  if (!(t > 0.0)) return s;
  for (int i = 0; i < n_; ++i) {
    const JerkPhase& ph = phases_[i];
    if (t < ph.duration) return integrate(s, ph.jerk, t);
    s = integrate(s, ph.jerk, ph.duration);
    if (ph.to_zero_accel) s.a = 0.0;
    t -= ph.duration;
  }
  return integrate(s, 0.0, t);  // past the end: coast (a rest state stays put)
}

JerkProfile JerkProfile::mirrored() const {
  JerkProfile m({-start_.p, -start_.v, -start_.a});
  for (int i = 0; i < n_; ++i) m.append(phases_[i].duration, -phases_[i].jerk, phases_[i].to_zero_accel);
  return m;
}

bool JerkProfile::check(double target_p, const AxisLimits& lim, double free_until, double tol) const {
  // Positions are held relative to the largest one the profile visits: a
  // brake from far outside the limits can carry the axis a long way.
  double p_extent = std::max({1.0, std::abs(start_.p), std::abs(target_p)});
  const double v_tol = tol * std::max({1.0, -lim.v_min, lim.v_max, std::abs(start_.v)});
  const double a_tol = tol * std::max({1.0, -lim.a_min, lim.a_max, std::abs(start_.a)});
  auto within = [&](const AxisState& s) {
    return s.v >= lim.v_min - v_tol && s.v <= lim.v_max + v_tol && s.a >= lim.a_min - a_tol &&
           s.a <= lim.a_max + a_tol;
  };
  AxisState s = start_;
  double t = 0.0;
  if (!std::isfinite(s.p) || !std::isfinite(s.v) || !std::isfinite(s.a)) return false;
  if (t >= free_until && !within(s)) return false;
  for (int i = 0; i < n_; ++i) {
    const JerkPhase& ph = phases_[i];
    if (!(ph.duration >= 0.0) || !std::isfinite(ph.duration)) return false;
    AxisState e = integrate(s, ph.jerk, ph.duration);
    if (ph.to_zero_accel) {
      if (std::abs(e.a) > a_tol) return false;  // only roundoff may be dropped
      e.a = 0.0;
    }
    const double t_end = t + ph.duration;
    if (t_end > free_until + 1e-12 * std::max(1.0, t_end)) {
      // Acceleration is linear in a phase, so its ends bound it; velocity is
      // quadratic and peaks where the acceleration crosses zero.
      if (!within(e)) return false;
      if (ph.jerk != 0.0) {
        const double tz = -s.a / ph.jerk;
        if (tz > 0.0 && tz < ph.duration && t + tz >= free_until && !within(integrate(s, ph.jerk, tz)))
          return false;
      }
    }
    s = e;
    t = t_end;
    p_extent = std::max(p_extent, std::abs(s.p));
  }
  return std::abs(s.p - target_p) <= tol * p_extent && std::abs(s.v) <= v_tol && std::abs(s.a) <= a_tol;
}

}  // namespace kestrel::time_optimal
