#include "landing_spot.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

namespace kestrel {
namespace {

constexpr double kSample = 0.25;  // m between the points checked along a column or a line

bool line_clear(const ObstacleMap& map, const Vec3& a, const Vec3& b, double clearance) {
  const double len = (b - a).norm();
  const int n = std::max(1, int(std::ceil(len / kSample)));
  for (int k = 0; k <= n; ++k)
    if (map.distance(a + (b - a) * (double(k) / n)) < clearance) return false;
  return true;
}

}  // namespace

bool column_clear(const ObstacleMap& map, const Vec3& p, double ground_z, double clearance) {
  const double bottom = ground_z + clearance;
  if (p.z() <= bottom) return map.distance(p) >= clearance;
  return line_clear(map, p, Vec3(p.x(), p.y(), bottom), clearance);
}

std::optional<double> mapped_ground_below(const ObstacleMap& map, const Vec3& p, double depth) {
  // Down in half-voxel steps from half a voxel below p; a point within a
  // voxel's half-diagonal of a centre is (about) in that voxel, whose top
  // is half a voxel up. Only a voxel below p and in its column counts: a
  // wall beside the vehicle, or an overhang, is nothing to stand on.
  const double res = map.resolution();
  for (double d = res / 2.0; d <= depth + 1e-9; d += res / 2.0) {
    const Vec3 q(p.x(), p.y(), p.z() - d);
    Vec3 centre;
    double dist = 0.0;
    if (!map.nearest(q, &centre, &dist) || dist > std::sqrt(3.0) / 2.0 * res) continue;
    const bool in_column = (centre.head<2>() - p.head<2>()).norm() <= res / std::sqrt(2.0) + 1e-9;
    if (in_column && centre.z() < p.z()) return centre.z() + res / 2.0;
  }
  return std::nullopt;
}

std::optional<double> mapped_ground_near(const ObstacleMap& map, const Vec3& p, double depth, double radius) {
  if (const std::optional<double> g = mapped_ground_below(map, p, depth)) return g;
  const double res = map.resolution();
  std::vector<double> found;
  int columns = 0;
  for (double r = res; r <= radius + 1e-9; r += res) {
    const int n = std::max(8, int(std::ceil(2 * M_PI * r / res)));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      ++columns;
      const std::optional<double> g = mapped_ground_below(map, p + r * Vec3(std::cos(a), std::sin(a), 0.0), depth);
      // A wall beside the vehicle maps right below p's height: no floor.
      if (g && *g <= p.z() - res) found.push_back(*g);
    }
  }
  // Mostly unknown (or walls) is no floor to count from.
  if (found.empty() || 4 * static_cast<int>(found.size()) < columns) return std::nullopt;
  std::nth_element(found.begin(), found.begin() + found.size() / 2, found.end());
  return found[found.size() / 2];
}

std::optional<double> LandingGround::update(const std::optional<double>& seen, const Eigen::Vector2d& xy) {
  if (seen) held_ = Seen{*seen, xy};
  else if (held_ && (xy - held_->xy).norm() > radius_) held_.reset();  // drifted off: what it saw was elsewhere
  return held_ ? std::optional<double>(held_->z) : std::nullopt;
}

std::optional<Vec3> find_landing_spot(const ObstacleMap& map, const Vec3& p, double ground_z,
                                      const LandingSpotConfig& cfg) {
  if (column_clear(map, p, ground_z, cfg.clearance)) return p;
  if (!(cfg.search_radius > 0) || !(cfg.step > 0)) return std::nullopt;
  for (double r = cfg.step; r <= cfg.search_radius + 1e-9; r += cfg.step) {
    // About one candidate per step of the ring's circumference.
    const int n = std::max(8, int(std::ceil(2 * M_PI * r / cfg.step)));
    std::optional<Vec3> best;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      const Vec3 q = p + r * Vec3(std::cos(a), std::sin(a), 0.0);
      if (!column_clear(map, q, ground_z, cfg.clearance) || !line_clear(map, p, q, cfg.clearance)) continue;
      // On a ring every candidate is as near; keep the one with the most room.
      if (!best || map.distance(Vec3(q.x(), q.y(), ground_z + cfg.clearance)) >
                       map.distance(Vec3(best->x(), best->y(), ground_z + cfg.clearance)))
        best = q;
    }
    if (best) return best;
  }
  return std::nullopt;
}

Vec3 LandingApproach::waypoint(const ObstacleMap& map, const Vec3& from, const Vec3& at, double ground_z,
                               std::string* note, double now) {
  if (!spot_) {
    const std::optional<Vec3> spot = find_landing_spot(map, from, ground_z, cfg_);
    spot_ = spot ? *spot : from;
    relocating_ = true;
    relocating_since_ = now;
    const double moved = (spot_->head<2>() - from.head<2>()).norm();
    if (note && (moved > 0 || !spot)) {
      std::ostringstream msg;
      msg << std::fixed << std::setprecision(2) << "landing: an obstacle is mapped under (" << from.x() << ", "
          << from.y() << "); " << (spot ? "coming down at (" : "no clear column within the search radius: down at (")
          << spot_->x() << ", " << spot_->y() << ")" << (spot ? ", " + std::to_string(moved) + " m away" : "");
      *note = msg.str();
    }
  }
  if (relocating_ && (at.head<2>() - spot_->head<2>()).norm() <= kOverSpot) relocating_ = false;
  if (relocating_ && cfg_.relocate_timeout > 0 && now - relocating_since_ > cfg_.relocate_timeout) {
    relocating_ = false;
    if (note) {
      std::ostringstream msg;
      msg << std::fixed << std::setprecision(2) << "landing: not over the clear spot (" << spot_->x() << ", "
          << spot_->y() << ") after " << cfg_.relocate_timeout << " s: coming down where the vehicle is (" << at.x()
          << ", " << at.y() << ")";
      *note = msg.str();
    }
    spot_ = at;
  }
  return relocating_ ? *spot_ : Vec3(spot_->x(), spot_->y(), ground_z);
}

}  // namespace kestrel
