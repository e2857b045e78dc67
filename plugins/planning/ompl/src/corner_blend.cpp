// Path-velocity decomposition for the geometric baselines: every corner of the
// polyline is rounded by one constant-acceleration (parabolic) blend, and the
// speed along the path comes from a backward and a forward pass over its
// straights and corners. The vehicle flies a corner at the speed its turn
// angle and a_max allow instead of stopping there.
//
// A blend of half-length s at speed v between the unit directions d_in and
// d_out starts s before the corner on the incoming leg and ends s after it on
// the outgoing one: u = v (d_out - d_in) / T with T = 2 s / v, so
// |u_i| <= a_max holds for v^2 <= 2 a_max s / |d_out - d_in|_inf, and the blend
// passes the corner at s |d_out - d_in| / 4, its largest distance from the
// polyline.
#include <algorithm>
#include <cmath>

#include "kestrel/ompl_planning/ompl_planner.hpp"

namespace kestrel::ompl_planning {
namespace {

struct Leg {
  Vec3 d;      ///< unit direction
  double len;  ///< length [m]
  double a;    ///< along-track acceleration with every axis within a_max
};

struct Corner {
  Vec3 turn = Vec3::Zero();  ///< d_out - d_in
  double turn_inf = 0.0;     ///< |turn|_inf: sets the acceleration of a blend
};

// Appends the speed profile along one straight: from speed va to vb over
// `len`, at most `cap` (va may start above it), along-track acceleration a.
void straight(const Vec3& d, double len, double va, double vb, double a, double cap, Trajectory* t, KinematicState* st) {
  auto push = [&](double dur, double acc) {
    if (!(dur > 1e-12)) return;
    const TrajectorySegment s{dur, st->p, st->v, d * acc};
    t->append(s);
    *st = s.end();
  };
  if (va > cap) {  // only a start above v_max: slow down to it first
    push((va - cap) / a, -a);
    len -= (va * va - cap * cap) / (2 * a);
    va = cap;
  }
  len = std::max(0.0, len);
  double vp = std::sqrt(std::max(0.0, (2 * a * len + va * va + vb * vb) / 2));
  vp = std::max(std::min(vp, cap), std::max(va, vb));
  const double ramps = (2 * vp * vp - va * va - vb * vb) / (2 * a);
  push((vp - va) / a, a);
  if (vp > 1e-9) push((len - ramps) / vp, 0.0);
  push((vp - vb) / a, -a);
}

}  // namespace

Trajectory corner_blended(const std::vector<Vec3>& wp_in, const Vec3& v_start, const CornerLimits& lim,
                          const std::function<bool(const Vec3&)>& clear, double start_time) {
  std::vector<Vec3> wp;
  for (const Vec3& p : wp_in)
    if (wp.empty() || (p - wp.back()).norm() > 1e-9) wp.push_back(p);
  Trajectory traj(start_time);
  if (wp.size() < 2) {  // nothing to fly: hold the start, at rest
    traj.append(TrajectorySegment{0.0, wp_in.front(), Vec3::Zero(), Vec3::Zero()});
    return traj;
  }
  const size_t n = wp.size() - 1;  // legs; corners (nodes) 1 .. n-1, node 0 the start, node n the goal
  std::vector<Leg> legs(n);
  for (size_t k = 0; k < n; ++k) {
    const Vec3 e = wp[k + 1] - wp[k];
    legs[k].len = e.norm();
    legs[k].d = e / legs[k].len;
    legs[k].a = lim.a_max / legs[k].d.cwiseAbs().maxCoeff();
  }
  KinematicState st{wp[0], v_start, Vec3::Zero()};
  // A start velocity off the first leg (only one too slow to matter, whose
  // run-out leg merged into the start) first brakes to rest, in place.
  double v0 = v_start.norm();
  if ((v_start - v0 * legs[0].d).norm() > 1e-9) {
    const double dur = v_start.cwiseAbs().maxCoeff() / lim.a_max;
    const TrajectorySegment brake{dur, wp[0], v_start, -v_start / dur};
    traj.append(brake);
    st = brake.end();
    st.v.setZero();
    v0 = 0.0;
  }
  const Trajectory prefix = traj;
  std::vector<Corner> corners(n + 1);
  // The largest blend each corner may get: half of each neighbouring leg, and
  // no farther from the corner than max_deviation; the first corner leaves the
  // first leg room to brake from the start speed.
  std::vector<double> room(n + 1, 0.0);
  for (size_t i = 1; i < n; ++i) {
    corners[i].turn = legs[i].d - legs[i - 1].d;
    corners[i].turn_inf = corners[i].turn.cwiseAbs().maxCoeff();
    double s = 0.5 * std::min(legs[i - 1].len, legs[i].len);
    const double turn = corners[i].turn.norm();
    if (turn > 1e-12) s = std::min(s, 4 * lim.max_deviation / turn);
    if (i == 1) s = std::min(s, std::max(0.0, legs[0].len - v0 * v0 / (2 * legs[0].a)));
    room[i] = s;
  }
  auto cap_at = [&](size_t i) {  // the fastest blend that fits in room[i]
    if (corners[i].turn_inf < 1e-12) return lim.v_max;
    return std::min(lim.v_max, std::sqrt(2 * lim.a_max * room[i] / corners[i].turn_inf));
  };

  for (int round = 0;; ++round) {
    // Backward pass from rest at the goal, forward pass from the start speed,
    // with every corner at its largest blend (a smaller blend only lengthens
    // the straights, so the speeds stay reachable).
    std::vector<double> v(n + 1, 0.0);
    auto straight_len = [&](size_t k) { return legs[k].len - room[k] - (k + 1 < n ? room[k + 1] : 0.0); };
    room[0] = 0.0;
    for (size_t i = n - 1; i >= 1; --i)
      v[i] = std::min(cap_at(i), std::sqrt(v[i + 1] * v[i + 1] + 2 * legs[i].a * std::max(0.0, straight_len(i))));
    v[0] = v0;
    for (size_t k = 0; k + 1 < n; ++k)
      v[k + 1] = std::min(v[k + 1], std::sqrt(v[k] * v[k] + 2 * legs[k].a * std::max(0.0, straight_len(k))));
    // Each corner's blend as large as its speed needs, no larger: the vehicle stays nearer the corner.
    std::vector<double> half(n + 1, 0.0);
    for (size_t i = 1; i < n; ++i)
      half[i] = v[i] > 1e-9 ? std::min(room[i], v[i] * v[i] * corners[i].turn_inf / (2 * lim.a_max) * (1 + 1e-9)) : 0.0;

    traj = prefix;
    st = prefix.empty() ? KinematicState{wp[0], v_start, Vec3::Zero()} : prefix.segments().back().end();
    st.v = prefix.empty() ? v_start : Vec3::Zero();
    std::vector<size_t> blocked;
    for (size_t k = 0; k < n; ++k) {
      const double len = legs[k].len - half[k] - (k + 1 < n ? half[k + 1] : 0.0);
      straight(legs[k].d, len, k == 0 ? v0 : v[k], k + 1 < n ? v[k + 1] : 0.0, legs[k].a, lim.v_max, &traj, &st);
      if (k + 1 == n || half[k + 1] <= 0.0) continue;
      const size_t i = k + 1;
      const double dur = 2 * half[i] / v[i];
      const TrajectorySegment b{dur, st.p, st.v, (v[i] * legs[i].d - st.v) / dur};
      traj.append(b);
      st = b.end();
      // The blend leaves the checked polyline: every sample of it is checked.
      // An even number of intervals: the middle, farthest from the corner's legs, is a sample.
      const int samples = 2 * (static_cast<int>(std::ceil(dur * v[i] / (2 * lim.check_step))) + 1);
      for (int j = 0; j <= samples; ++j)
        if (!clear(b.at(dur * j / samples).p)) {
          blocked.push_back(i);
          break;
        }
    }
    if (blocked.empty()) return traj;
    // A blocked corner is cut shorter (a quarter of the blend: a sixteenth of the
    // deviation), and after three tries the vehicle stops there, on the polyline.
    for (size_t i : blocked) room[i] = round < 2 ? half[i] / 4 : 0.0;
  }
}

}  // namespace kestrel::ompl_planning
