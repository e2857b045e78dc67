#pragma once
// The LiDAR's per-point noise generator: small enough to live in a sweep that
// is cast column by column (LidarModel::SweepInProgress).
#include <cmath>
#include <cstdint>

namespace kestrel::sim {

/// Per-point noise for one sweep. A sweep needs ~250k random numbers; drawn
/// through std::mt19937_64 and std::normal_distribution they cost more than
/// the ray casting itself. xoshiro256** (seeded once per sweep from the
/// caller's generator, so runs stay reproducible) with paired Box-Muller
/// normals is several times cheaper and statistically more than enough.
class NoiseStream {
 public:
  explicit NoiseStream(uint64_t seed) {
    for (uint64_t& w : s_) {  // SplitMix64 expands the seed into the state
      seed += 0x9E3779B97F4A7C15ull;
      uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      w = z ^ (z >> 31);
    }
  }
  /// Uniform in [0, 1).
  float uniform() { return float(next() >> 40) * 0x1.0p-24f; }
  /// Standard normal.
  float normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const float u1 = 1.0f - uniform();  // (0, 1]: log stays finite
    const float u2 = uniform();
    const float r = std::sqrt(-2.0f * std::log(u1));
    const float a = 2.0f * float(M_PI) * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  uint64_t s_[4];
  float spare_ = 0.f;
  bool has_spare_ = false;
};

}  // namespace kestrel::sim
