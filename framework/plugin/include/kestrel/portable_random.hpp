#pragma once
// Draws that mean the same on every machine and standard library: a seed must
// give the same campaign flight on every node of a cluster (docs/campaigns.md).
//
// The standard specifies std::mt19937_64 bit for bit, but not
// std::uniform_real_distribution (libstdc++, libc++ and MSVC turn the same
// engine output into different doubles) nor std::hash (implementation-defined,
// and allowed to change between releases). So: the engine stays, the
// distribution and the string hash are ours.
//
// portable_uniform() is the formula libstdc++ uses for a 64-bit engine
// (one draw, divided by 2^64, kept below 1): with GCC the draws, and so every
// generated world and campaign run drawn before, are unchanged.
//
// What this cannot promise: the arithmetic done *with* a draw may still round
// differently between CPUs and compilers (-ffp-contract, FMA under -march with
// AVX2/AVX-512, x87 on 32-bit x86, -ffast-math). docs/campaigns.md says more.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace kestrel {

/// FNV-1a, 64 bit: a fixed string hash (names to seeds), the same everywhere.
constexpr uint64_t fnv1a64(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ull;  // the offset basis
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;  // the 64-bit FNV prime
  }
  return h;
}

/// Uniform in [0, 1) from one 64-bit engine output.
inline double unit_interval(uint64_t bits) {
  const double u = static_cast<double>(bits) * 0x1.0p-64;  // rounds to nearest, may reach 1.0
  return u < 1.0 ? u : 0x1.fffffffffffffp-1;                // the largest double below 1
}

/// Uniform in [lo, hi) from a 64-bit engine (std::mt19937_64).
template <class Engine64>
double portable_uniform(Engine64& engine, double lo, double hi) {
  static_assert(Engine64::min() == 0 && Engine64::max() == UINT64_MAX, "needs a full 64-bit engine");
  return unit_interval(engine()) * (hi - lo) + lo;
}

/// An index uniform in [0, n) (n > 0): for resampling.
template <class Engine64>
size_t portable_index(Engine64& engine, size_t n) {
  const auto i = static_cast<size_t>(unit_interval(engine()) * static_cast<double>(n));
  return i < n ? i : n - 1;
}

/// Normal deviates by Marsaglia's polar method (Marsaglia & Bray 1964), the
/// method libstdc++'s std::normal_distribution uses: with GCC the same values,
/// pair for pair. Like the standard's, an object keeps the second deviate of
/// a pair for its next call.
class PortableNormal {
 public:
  explicit PortableNormal(double mean = 0.0, double stddev = 1.0) : mean_(mean), stddev_(stddev) {}

  template <class Engine64>
  double operator()(Engine64& engine) {
    double z;
    if (has_spare_) {
      has_spare_ = false;
      z = spare_;
    } else {
      double x, y, r2;
      do {  // a point uniform in the unit disc, the centre excluded
        x = 2.0 * unit_interval(engine()) - 1.0;
        y = 2.0 * unit_interval(engine()) - 1.0;
        r2 = x * x + y * y;
      } while (r2 > 1.0 || r2 == 0.0);
      const double scale = std::sqrt(-2 * std::log(r2) / r2);
      spare_ = x * scale;
      has_spare_ = true;
      z = y * scale;
    }
    return z * stddev_ + mean_;
  }

 private:
  double mean_, stddev_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace kestrel
