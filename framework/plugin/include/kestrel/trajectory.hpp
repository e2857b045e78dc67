#pragma once
// The planner's output: a time-parameterised piecewise-constant-acceleration
// trajectory (a chain of the paper's motion primitives), sampled by the tracker.
#include <algorithm>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel {

/// Position, velocity and acceleration at one instant.
struct KinematicState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
};

/// One primitive: constant acceleration u for `duration` from (p0, v0).
struct TrajectorySegment {
  double duration = 0.0;
  Vec3 p0 = Vec3::Zero();
  Vec3 v0 = Vec3::Zero();
  Vec3 u = Vec3::Zero();

  KinematicState at(double t) const {
    KinematicState s;
    s.p = p0 + t * v0 + 0.5 * t * t * u;
    s.v = v0 + t * u;
    s.a = u;
    return s;
  }
  KinematicState end() const { return at(duration); }
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(double start_time) : start_time_(start_time) {}

  double start_time() const { return start_time_; }
  double duration() const { return duration_; }
  double end_time() const { return start_time_ + duration_; }
  bool empty() const { return segments_.empty(); }
  const std::vector<TrajectorySegment>& segments() const { return segments_; }

  void set_start_time(double t) { start_time_ = t; }

  /// Appends a primitive. Precondition: duration >= 0.
  void append(const TrajectorySegment& s) {
    segments_.push_back(s);
    duration_ += s.duration;
  }

  /// State at absolute time t; clamped to the start, and after the end the
  /// final state is held with zero acceleration (the vehicle stops there).
  KinematicState sample(double t) const {
    if (segments_.empty()) return {};
    double local = t - start_time_;
    if (local <= 0.0) return segments_.front().at(0.0);
    for (const auto& s : segments_) {
      if (local <= s.duration) return s.at(local);
      local -= s.duration;
    }
    KinematicState e = segments_.back().end();
    e.a.setZero();
    return e;
  }

  /// The part of this trajectory up to absolute time t (kept on replanning).
  Trajectory prefix(double t) const {
    Trajectory out(start_time_);
    double local = t - start_time_;
    for (const auto& s : segments_) {
      if (local <= 0.0) break;
      TrajectorySegment c = s;
      c.duration = std::min(s.duration, local);
      out.append(c);
      local -= s.duration;
    }
    return out;
  }

  /// This trajectory's prefix up to tail.start_time(), then `tail`.
  Trajectory spliced(const Trajectory& tail) const {
    Trajectory out = prefix(tail.start_time());
    for (const auto& s : tail.segments()) out.append(s);
    return out;
  }

  /// Positions every dt seconds (inclusive of both ends), for checks and plots.
  std::vector<Vec3> sample_positions(double dt) const {
    std::vector<Vec3> out;
    if (segments_.empty() || dt <= 0.0) return out;
    for (double t = start_time_; t < end_time(); t += dt) out.push_back(sample(t).p);
    out.push_back(sample(end_time()).p);
    return out;
  }

 private:
  double start_time_ = 0.0;
  double duration_ = 0.0;
  std::vector<TrajectorySegment> segments_;
};

}  // namespace kestrel
