// bin8_avx512: eight points of a scan binned at once (see point_binning.hpp).
// The scalar rule costs some sixty instructions a point (float to double,
// the range, three floors, the box test, the slot); here they are shared by
// eight. Rounding is spelled out (the *_round_pd forms) so that no multiply
// and add are fused: the range must round exactly as the scalar rule's does.
#include "point_binning.hpp"

#if KESTREL_VOXEL_WINDOW_AVX512

#include <immintrin.h>

// GCC 12 flags the 512-bit intrinsics' internal undefined operand ("__Y is
// used uninitialized"): a false positive of its headers.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "slot_avx512.hpp"

namespace kestrel {
namespace mapping {
namespace {

constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;

// Voxel index along one axis: floor(c * inv_res), as floor_int in voxel_window.cpp.
__attribute__((target("avx512f,avx512vl"))) inline __m256i floor_key(__m512d c, __m512d inv_res) {
  return _mm512_cvttpd_epi32(
      _mm512_roundscale_pd(_mm512_mul_round_pd(c, inv_res, kNearest), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
}

// Lanes whose key lies in [lo, lo + n).
__attribute__((target("avx512f,avx512vl"))) inline __mmask8 inside(__m256i k, int lo, unsigned n) {
  return _mm256_cmplt_epu32_mask(_mm256_sub_epi32(k, _mm256_set1_epi32(lo)), _mm256_set1_epi32(static_cast<int>(n)));
}

}  // namespace

__attribute__((target("avx512f,avx512vl"))) unsigned bin8_avx512(const BinBox& b, const Vec3f* p, int32_t key[3][8],
                                                                  uint32_t slot[8]) {
  // The 24 floats x0 y0 z0 x1 ... of eight points, split into x, y and z.
  const float* f = p->data();
  const __m512 lo16 = _mm512_loadu_ps(f);
  const __m512 hi8 = _mm512_maskz_loadu_ps(0x00FF, f + 16);
  const __m512i ix = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 0, 0, 0, 0, 0, 0, 0, 0);
  const __m512i one = _mm512_set1_epi32(1);
  const __m512i iy = _mm512_add_epi32(ix, one), iz = _mm512_add_epi32(iy, one);
  const __m512d x = _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(lo16, ix, hi8)));
  const __m512d y = _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(lo16, iy, hi8)));
  const __m512d z = _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(lo16, iz, hi8)));
  const __m512d dx = _mm512_sub_round_pd(x, _mm512_set1_pd(b.ox), kNearest);
  const __m512d dy = _mm512_sub_round_pd(y, _mm512_set1_pd(b.oy), kNearest);
  const __m512d dz = _mm512_sub_round_pd(z, _mm512_set1_pd(b.oz), kNearest);
  const __m512d r2 = _mm512_add_round_pd(
      _mm512_add_round_pd(_mm512_mul_round_pd(dx, dx, kNearest), _mm512_mul_round_pd(dy, dy, kNearest), kNearest),
      _mm512_mul_round_pd(dz, dz, kNearest), kNearest);
  // Ordered: a NaN range (a non-finite point) fails it.
  const __mmask8 near = _mm512_cmp_pd_mask(r2, _mm512_set1_pd(b.r2max), _CMP_LE_OQ);
  const __m512d inv = _mm512_set1_pd(b.inv_res);
  const __m256i kx = floor_key(x, inv), ky = floor_key(y, inv), kz = floor_key(z, inv);
  const __mmask8 in = near & inside(kx, b.lx, b.nx) & inside(ky, b.ly, b.ny) & inside(kz, b.lz, b.nz);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(key[0]), kx);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(key[1]), ky);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(key[2]), kz);
  const __m256i s = slot8(_mm256_and_si256(kx, _mm256_set1_epi32(b.mx)), _mm256_and_si256(ky, _mm256_set1_epi32(b.my)),
                          _mm256_and_si256(kz, _mm256_set1_epi32(b.mz)), b.brick_bits_x, b.brick_bits_y);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(slot), s);
  return in;
}

}  // namespace mapping
}  // namespace kestrel

#endif
