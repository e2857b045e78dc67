#pragma once
// LocalGrid::slot() for eight voxels at once (ring positions already masked),
// shared by the AVX-512 code of the core. Only for translation units that
// are compiled for x86 (KESTREL_VOXEL_WINDOW_AVX512).
#include <immintrin.h>

#include "kestrel/mapping/local_grid.hpp"

namespace kestrel {
namespace mapping {

/// slot(px, py, pz) lane by lane, for ring positions px, py, pz (key & mask);
/// brick_bits_x / _y as in RayGrid.
__attribute__((target("avx512f,avx512vl"))) inline __m256i slot8(__m256i px, __m256i py, __m256i pz,
                                                                  int brick_bits_x, int brick_bits_y) {
  const __m256i seven = _mm256_set1_epi32(7);
  const __m128i shift_y = _mm_cvtsi32_si128(brick_bits_x);
  const __m128i shift_z = _mm_cvtsi32_si128(brick_bits_x + brick_bits_y);
  const __m256i inner = _mm256_or_si256(
      _mm256_and_si256(px, seven), _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(py, seven), 3),
                                                   _mm256_slli_epi32(_mm256_and_si256(pz, seven), 6)));
  const __m256i brick = _mm256_or_si256(
      _mm256_srli_epi32(px, LocalGrid::kBrickBits),
      _mm256_or_si256(_mm256_sll_epi32(_mm256_srli_epi32(py, LocalGrid::kBrickBits), shift_y),
                      _mm256_sll_epi32(_mm256_srli_epi32(pz, LocalGrid::kBrickBits), shift_z)));
  return _mm256_or_si256(_mm256_slli_epi32(brick, 3 * LocalGrid::kBrickBits), inner);
}

}  // namespace mapping
}  // namespace kestrel
