#include <cmath>
#include <stdexcept>

#include "kestrel/sim/imu.hpp"
#include "kestrel/portable_random.hpp"

namespace kestrel::sim {

void GnssConfig::validate() const {
  if (!(rate_hz > 0 && rate_hz <= 50)) throw std::invalid_argument("GNSS config: rate_hz must be in (0, 50]");
  if (!(sigma_open >= 0) || !(sigma_blocked >= 0) || !(vertical_factor > 0))
    throw std::invalid_argument("GNSS config: sigmas must be >= 0 and vertical_factor > 0");
  if (!(error_tau > 0)) throw std::invalid_argument("GNSS config: error_tau must be > 0");
  if (!(min_sky >= 0 && min_sky <= 1)) throw std::invalid_argument("GNSS config: min_sky must be in [0, 1]");
}

GnssModel::GnssModel(const GnssConfig& config) : config_(config) { config_.validate(); }

double GnssModel::sky_visibility(const World& world, const Vec3& p, double t) {
  // Satellites are spread over the sky above the receiver's elevation mask
  // (15 deg); a building between receiver and satellite blocks or reflects
  // that signal. Sample the sky on a fixed grid of directions.
  constexpr int kRings = 4, kAzimuths = 16;
  constexpr double kMask = 15.0 * M_PI / 180;
  int open = 0;
  for (int r = 0; r < kRings; ++r) {
    const double el = kMask + (r + 0.5) * (M_PI / 2 - kMask) / kRings;
    for (int a = 0; a < kAzimuths; ++a) {
      const double az = 2 * M_PI * (a + 0.5 * (r % 2)) / kAzimuths;
      const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      if (!world.raycast(p, d, 300.0, t)) ++open;
    }
  }
  return double(open) / (kRings * kAzimuths);
}

std::optional<GnssFix> GnssModel::measure(const World& world, const TruthState& truth, Rng& rng) {
  const double dt = last_t_ < 0 ? 1.0 / config_.rate_hz : std::max(truth.t - last_t_, 0.0);
  last_t_ = truth.t;
  const double sky = sky_visibility(world, truth.pose.position, truth.t);
  // Fewer satellites and multipath near facades: the error grows with the blocked sky.
  const double sigma = config_.sigma_open + config_.sigma_blocked * (1.0 - sky);
  const double phi = std::exp(-dt / config_.error_tau);
  const double k = std::sqrt(1.0 - phi * phi);
  PortableNormal n(0.0, 1.0);
  const double ex = n(rng), ey = n(rng), ez = n(rng);
  error_ = phi * error_ + k * sigma * Vec3(ex, ey, config_.vertical_factor * ez);
  if (sky < config_.min_sky) return std::nullopt;  // indoors or deep in a canyon: no fix
  GnssFix f;
  f.t = truth.t;
  f.position = truth.pose.position + error_;
  f.sigma = sigma;
  f.sky = sky;
  return f;
}

}  // namespace kestrel::sim
