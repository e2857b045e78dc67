#pragma once
// Motion primitives: constant acceleration u over tau (the paper's F_{u,s}), and
// the two-piece boundary primitives that join an off-lattice state (the start,
// or the goal position) to the lattice. Every primitive is one or two
// kestrel::TrajectorySegments, so the trajectory is continuous in p and v.
#include <array>

#include "kestrel/trajectory.hpp"

namespace kestrel::lattice {

struct Primitive {
  std::array<TrajectorySegment, 2> seg{};
  int count = 0;           ///< segments used (1 or 2)
  double duration = 0.0;   ///< [s]
  double control = 0.0;    ///< integral of ||u||^2 dt: the paper's ||u||^2 tau

  KinematicState end() const { return seg[static_cast<size_t>(count - 1)].end(); }
  void push(const TrajectorySegment& s) {
    seg[static_cast<size_t>(count++)] = s;
    duration += s.duration;
    control += s.u.squaredNorm() * s.duration;
  }
};

/// Constant acceleration u for tau from (p0, v0).
Primitive constant_acceleration(const Vec3& p0, const Vec3& v0, const Vec3& u, double tau);

/// Per axis: accelerations (a1 for T/2, then a2 for T/2) that move (p0, v0) to
/// (p1, v1) in time T. Unique; always exists for T > 0.
void two_piece(double p0, double v0, double p1, double v1, double T, double* a1, double* a2);

/// Two synchronised half-segments from (p0, v0) to (p1, v1) over T (two_piece per axis).
Primitive two_piece_primitive(const Vec3& p0, const Vec3& v0, const Vec3& p1, const Vec3& v1, double T);

/// Shortest two-piece primitive (durations on a 50 ms grid up to t_max) from
/// (p0, v0) to rest at p1 with |u_i| <= u_max and every axis' speed within
/// max(v_max, |v0_i|) (the norm too when `euclidean`). False if none exists.
bool two_piece_to_rest(const Vec3& p0, const Vec3& v0, const Vec3& p1, double u_max, double v_max, bool euclidean,
                       double t_max, Primitive* out);

/// Braking to rest from (p0, v0): every axis stops together, the fastest at u_max.
Primitive brake_to_rest(const Vec3& p0, const Vec3& v0, double u_max);

/// Rest-to-rest move by `delta` with the shortest common duration that keeps
/// |u| <= u_max and |v| <= v_max on every axis (bang-bang, two halves).
Primitive rest_to_rest(const Vec3& p0, const Vec3& delta, double u_max, double v_max);

}  // namespace kestrel::lattice
