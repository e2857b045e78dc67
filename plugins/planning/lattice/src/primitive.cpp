#include "kestrel/lattice/primitive.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::lattice {

Primitive constant_acceleration(const Vec3& p0, const Vec3& v0, const Vec3& u, double tau) {
  Primitive p;
  TrajectorySegment s;
  s.duration = tau;
  s.p0 = p0;
  s.v0 = v0;
  s.u = u;
  p.push(s);
  return p;
}

void two_piece(double p0, double v0, double p1, double v1, double T, double* a1, double* a2) {
  // v1 = v0 + (a1 + a2) T/2 ;  p1 = p0 + v0 T + (3 a1 + a2) T^2 / 8
  const double sum = 2.0 * (v1 - v0) / T;
  const double w = 8.0 * (p1 - p0 - v0 * T) / (T * T);  // = 3 a1 + a2
  *a1 = 0.5 * (w - sum);
  *a2 = sum - *a1;
}

Primitive two_piece_primitive(const Vec3& p0, const Vec3& v0, const Vec3& p1, const Vec3& v1, double T) {
  Vec3 a1, a2;
  for (int i = 0; i < 3; ++i) two_piece(p0[i], v0[i], p1[i], v1[i], T, &a1[i], &a2[i]);
  Primitive p;
  TrajectorySegment s;
  s.duration = 0.5 * T;
  s.p0 = p0;
  s.v0 = v0;
  s.u = a1;
  p.push(s);
  const KinematicState mid = s.end();
  s.p0 = mid.p;
  s.v0 = mid.v;
  s.u = a2;
  p.push(s);
  return p;
}

bool two_piece_to_rest(const Vec3& p0, const Vec3& v0, const Vec3& p1, double u_max, double v_max, bool euclidean,
                       double t_max, Primitive* out) {
  constexpr double kStep = 0.05, kEps = 1e-9;
  for (double T = kStep; T <= t_max + kEps; T += kStep) {
    Vec3 a1, a2;
    bool ok = true;
    for (int i = 0; i < 3 && ok; ++i) {
      two_piece(p0[i], v0[i], p1[i], 0.0, T, &a1[i], &a2[i]);
      ok = std::abs(a1[i]) <= u_max + kEps && std::abs(a2[i]) <= u_max + kEps &&
           std::abs(v0[i] + 0.5 * T * a1[i]) <= std::max(v_max, std::abs(v0[i])) + kEps;
    }
    if (ok && euclidean && (v0 + 0.5 * T * a1).norm() > std::max(v_max, v0.norm()) + kEps) ok = false;
    if (!ok) continue;
    *out = two_piece_primitive(p0, v0, p1, Vec3::Zero(), T);
    return true;
  }
  return false;
}

Primitive brake_to_rest(const Vec3& p0, const Vec3& v0, double u_max) {
  const double T = std::max(v0.cwiseAbs().maxCoeff() / u_max, 1e-3);
  return constant_acceleration(p0, v0, -v0 / T, T);
}

Primitive rest_to_rest(const Vec3& p0, const Vec3& delta, double u_max, double v_max) {
  // Bang-bang over T: peak |v| = 2|D|/T, |u| = 4|D|/T^2.
  const double D = delta.norm();  // conservative for both velocity-limit norms
  const double T = std::max({2.0 * D / v_max, 2.0 * std::sqrt(D / u_max), 1e-3});
  return two_piece_primitive(p0, Vec3::Zero(), p0 + delta, Vec3::Zero(), T);
}

}  // namespace kestrel::lattice
