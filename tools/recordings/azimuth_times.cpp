#include "azimuth_times.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kestrel::recordings {
namespace {
double azimuth(const LidarPoint& p) { return std::atan2(p.y, p.x); }

// a - b wrapped into (-pi, pi].
double wrapped(double a, double b) {
  double d = std::fmod(a - b, 2 * M_PI);
  if (d > M_PI) d -= 2 * M_PI;
  if (d <= -M_PI) d += 2 * M_PI;
  return d;
}
}  // namespace

const char* to_string(Rotation r) {
  return r == Rotation::Clockwise ? "clockwise seen from above (azimuth falling)"
                                  : "counter-clockwise seen from above (azimuth rising)";
}

Rotation rotation_from_order(const std::vector<LidarPoint>& points) {
  if (points.size() < 3) throw std::invalid_argument("too few points to tell the sense of rotation");
  // Steps between neighbours: small ones (a column to the next, a beam to the
  // next within a column) add up to the turn; a jump of more than 30 degrees
  // is a gap in the returns, whose sense is unknown, so it is left out.
  double turn = 0, moved = 0;
  for (size_t i = 1; i < points.size(); ++i) {
    const double d = wrapped(azimuth(points[i]), azimuth(points[i - 1]));
    if (std::abs(d) > M_PI / 6) continue;
    turn += d;
    moved += std::abs(d);
  }
  // A sweep in firing order turns one way: its steps nearly all agree.
  if (moved < M_PI || std::abs(turn) < 0.8 * moved)
    throw std::invalid_argument("the point order shows no steady sense of rotation (the cloud is not in firing order)");
  return turn < 0 ? Rotation::Clockwise : Rotation::CounterClockwise;
}

void times_from_azimuth(std::vector<LidarPoint>* points, Rotation sense, double period) {
  if (points->empty()) return;
  const double start = azimuth(points->front());
  const double sign = sense == Rotation::Clockwise ? -1.0 : 1.0;
  // How far along its row a point is: an organised cloud's rows each start
  // the sweep again (LidarPoint::column), an unorganised one is one row.
  const size_t n = points->size();
  uint16_t columns = 0;
  for (const LidarPoint& p : *points) columns = std::max(columns, p.column);
  auto early = [&](size_t i) {
    return columns > 0 ? (*points)[i].column < columns / 2 : i < n / 2;
  };
  for (size_t i = 0; i < n; ++i) {
    LidarPoint& p = (*points)[i];
    double swept = std::fmod(sign * (azimuth(p) - start), 2 * M_PI);
    if (swept < 0) swept += 2 * M_PI;
    // A point early in the order that reads as nearly a full turn on was
    // fired just before the first one's azimuth (a beam's azimuth offset),
    // not at the sweep's end.
    if (early(i) && swept > 1.5 * M_PI) swept = 0;
    p.time = static_cast<float>(period * swept / (2 * M_PI));
  }
}

}  // namespace kestrel::recordings
