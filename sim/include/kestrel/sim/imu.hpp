#pragma once
// The flight controller's inertial output (specific force, angular rate and
// its fused attitude) and an optional GNSS whose error grows where buildings
// block the sky and that has no fix indoors.
#include <optional>
#include <random>

#include "kestrel/ground_truth.hpp"
#include "kestrel/sim/attitude_filter.hpp"
#include "kestrel/sim/world.hpp"

namespace kestrel::sim {

using Rng = std::mt19937_64;

/// Where the IMU's fused attitude comes from.
enum class AttitudeSource {
  Noise,   ///< the truth times a correlated error of attitude_noise (an idealised estimate)
  Filter,  ///< a flight controller's complementary filter on the simulated gyro and accelerometer
};

struct ImuConfig {
  double rate_hz = 50.0;
  double accel_noise_density = 0.02;   ///< m/s^2/sqrt(Hz), white
  double accel_bias_walk = 0.002;      ///< m/s^3/sqrt(Hz), random walk of the bias
  double accel_bias_initial = 0.03;    ///< m/s^2, 1-sigma per axis at start
  double gyro_noise_density = 0.003;   ///< rad/s/sqrt(Hz)
  double gyro_bias_walk = 0.0002;      ///< rad/s^2/sqrt(Hz)
  double gyro_bias_initial = 0.002;    ///< rad/s
  double attitude_noise = 0.2 * M_PI / 180;  ///< rad, 1-sigma of the fused roll/pitch/yaw
  double attitude_noise_tau = 0.5;     ///< s, correlation time of that noise (it is filtered, not white)
  double yaw_drift_walk = 0.002;       ///< rad/sqrt(s): fused yaw wanders slowly (Noise source)
  AttitudeSource attitude_source = AttitudeSource::Noise;
  AttitudeFilterConfig attitude_filter;  ///< the Filter source's gains
  // The frame's vibration at the rotor frequency, sampled (and aliased) at rate_hz.
  double vibration_accel = 0.0;  ///< m/s^2 RMS per axis
  double vibration_gyro = 0.0;   ///< rad/s RMS per axis
  double vibration_hz = 87.0;    ///< rotor frequency
  void validate() const;
};

/// Stateful: the biases and the attitude error evolve from sample to sample.
class ImuModel {
 public:
  ImuModel(const ImuConfig& config, Rng& rng);
  const ImuConfig& config() const { return config_; }
  /// A measurement of `truth` (whose acceleration is in map, angular
  /// velocity in body). Samples must come in time order.
  ImuSample measure(const TruthState& truth, Rng& rng);
  const Vec3& accel_bias() const { return accel_bias_; }
  double yaw_drift() const { return yaw_drift_; }

 private:
  ImuConfig config_;
  Vec3 accel_bias_, gyro_bias_, attitude_error_ = Vec3::Zero();
  Vec3 vibration_phase_ = Vec3::Zero();  ///< rad per axis, drawn once
  AttitudeFilter filter_;
  double yaw_drift_ = 0.0;
  double last_t_ = -1.0;
};

struct GnssConfig {
  bool enabled = false;
  double rate_hz = 5.0;
  double sigma_open = 0.5;        ///< m, horizontal 1-sigma under open sky
  double sigma_blocked = 6.0;     ///< m, added in proportion to the blocked sky
  double vertical_factor = 1.8;   ///< vertical error / horizontal error
  double error_tau = 20.0;        ///< s, correlation time (multipath wanders slowly)
  double min_sky = 0.25;          ///< visible sky fraction below which there is no fix
  void validate() const;
};

struct GnssFix {
  double t = 0.0;
  Vec3 position = Vec3::Zero();  ///< map frame
  double sigma = 0.0;            ///< m, horizontal 1-sigma the receiver reports
  double sky = 1.0;              ///< visible sky fraction in [0, 1]
};

class GnssModel {
 public:
  GnssModel(const GnssConfig& config);
  const GnssConfig& config() const { return config_; }
  /// A fix at the truth's position, or nullopt where too little sky is visible.
  std::optional<GnssFix> measure(const World& world, const TruthState& truth, Rng& rng);
  /// Fraction of the sky above 15 deg elevation not blocked by the world at p.
  static double sky_visibility(const World& world, const Vec3& p, double t);

 private:
  GnssConfig config_;
  Vec3 error_ = Vec3::Zero();
  double last_t_ = -1.0;
};

}  // namespace kestrel::sim
