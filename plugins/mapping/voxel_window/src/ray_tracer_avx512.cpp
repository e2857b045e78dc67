// trace_rays_avx512: eight DDA walks side by side. One ray's steps form a
// dependency chain (compare, select, add) that keeps a scalar core mostly
// waiting; eight independent rays in the lanes of one register fill that
// wait. The arithmetic is trace_ray's, lane by lane, so each ray visits
// exactly the same voxels; compiled for AVX-512 only in this function and
// used only when the CPU has it (avx512_available()). Also home of the
// switch between the AVX-512 and the portable paths (set_vector_paths).
#include "ray_tracer.hpp"

#include <atomic>

namespace kestrel {
namespace mapping {
namespace {
std::atomic<bool> vector_paths_enabled{true};
}  // namespace

void set_vector_paths(bool enabled) { vector_paths_enabled.store(enabled, std::memory_order_relaxed); }

}  // namespace mapping
}  // namespace kestrel

#if KESTREL_VOXEL_WINDOW_AVX512

#include <immintrin.h>

#include <limits>

#include "slot_avx512.hpp"

namespace kestrel {
namespace mapping {

bool avx512_available() {
  static const bool ok = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return ok && vector_paths_enabled.load(std::memory_order_relaxed);
}

__attribute__((target("avx512f,avx512vl"))) uint32_t* trace_rays_avx512(const RayGrid& g, const VoxelKey& o,
                                                                         const RaySetup* rays, int count,
                                                                         uint32_t* out, size_t* visits) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  alignas(64) double t[3][8], dt[3][8];
  alignas(32) int32_t step[3][8], rem[3][8], steps[8];
  for (int l = 0; l < 8; ++l) {
    const bool used = l < count;
    steps[l] = used ? rays[l].steps : 0;
    for (int a = 0; a < 3; ++a) {
      t[a][l] = used ? rays[l].t[a] : kInf;
      dt[a][l] = used ? rays[l].dt[a] : 0.0;
      step[a][l] = used ? rays[l].step[a] : 0;
      rem[a][l] = used ? rays[l].rem[a] : 0;
    }
  }
  __m512d tx = _mm512_load_pd(t[0]), ty = _mm512_load_pd(t[1]), tz = _mm512_load_pd(t[2]);
  const __m512d dtx = _mm512_load_pd(dt[0]), dty = _mm512_load_pd(dt[1]), dtz = _mm512_load_pd(dt[2]);
  const __m256i sx = _mm256_load_si256(reinterpret_cast<const __m256i*>(step[0]));
  const __m256i sy = _mm256_load_si256(reinterpret_cast<const __m256i*>(step[1]));
  const __m256i sz = _mm256_load_si256(reinterpret_cast<const __m256i*>(step[2]));
  __m256i rx = _mm256_load_si256(reinterpret_cast<const __m256i*>(rem[0]));
  __m256i ry = _mm256_load_si256(reinterpret_cast<const __m256i*>(rem[1]));
  __m256i rz = _mm256_load_si256(reinterpret_cast<const __m256i*>(rem[2]));
  const __m256i nsteps = _mm256_load_si256(reinterpret_cast<const __m256i*>(steps));
  __m256i x = _mm256_set1_epi32(o.x()), y = _mm256_set1_epi32(o.y()), z = _mm256_set1_epi32(o.z());
  const __m512d inf = _mm512_set1_pd(kInf);
  const __m256i one = _mm256_set1_epi32(1), zero = _mm256_setzero_si256();
  const __m256i lx = _mm256_set1_epi32(g.lx), ly = _mm256_set1_epi32(g.ly), lz = _mm256_set1_epi32(g.lz);
  const __m256i nx = _mm256_set1_epi32(static_cast<int>(g.nx)), ny = _mm256_set1_epi32(static_cast<int>(g.ny)),
                nz = _mm256_set1_epi32(static_cast<int>(g.nz));
  const __m256i mx = _mm256_set1_epi32(g.mx), my = _mm256_set1_epi32(g.my), mz = _mm256_set1_epi32(g.mz);
  const __m256i low5 = _mm256_set1_epi32(31);
  uint32_t* const visited = g.visited;
  size_t n = 0;
  alignas(32) uint32_t slots[8];

  __mmask8 alive = _mm256_cmpgt_epi32_mask(nsteps, zero);
  for (int i = 0; alive; ++i) {
    // Lanes whose ray still has steps (trace_ray's loop condition i < steps).
    __mmask8 act = alive & _mm256_cmpgt_epi32_mask(nsteps, _mm256_set1_epi32(i));
    alive = act;
    if (!act) break;
    if (i > 0) {
      const __mmask8 bx = _mm512_mask_cmp_pd_mask(act, tx, ty, _CMP_LE_OQ) & _mm512_cmp_pd_mask(tx, tz, _CMP_LE_OQ);
      const __mmask8 by = static_cast<__mmask8>(~bx) & _mm512_mask_cmp_pd_mask(act, ty, tz, _CMP_LE_OQ);
      const __mmask8 bz = act & static_cast<__mmask8>(~(bx | by));
      x = _mm256_mask_add_epi32(x, bx, x, sx);
      y = _mm256_mask_add_epi32(y, by, y, sy);
      z = _mm256_mask_add_epi32(z, bz, z, sz);
      rx = _mm256_mask_sub_epi32(rx, bx, rx, one);
      ry = _mm256_mask_sub_epi32(ry, by, ry, one);
      rz = _mm256_mask_sub_epi32(rz, bz, rz, one);
      // t = stepped ? (steps left on the axis ? t + dt : inf) : t
      const __mmask8 ex = _mm256_cmpeq_epi32_mask(rx, zero), ey = _mm256_cmpeq_epi32_mask(ry, zero),
                     ez = _mm256_cmpeq_epi32_mask(rz, zero);
      tx = _mm512_mask_mov_pd(_mm512_mask_add_pd(tx, bx & static_cast<__mmask8>(~ex), tx, dtx), bx & ex, inf);
      ty = _mm512_mask_mov_pd(_mm512_mask_add_pd(ty, by & static_cast<__mmask8>(~ey), ty, dty), by & ey, inf);
      tz = _mm512_mask_mov_pd(_mm512_mask_add_pd(tz, bz & static_cast<__mmask8>(~ez), tz, dtz), bz & ez, inf);
    }
    // A ray that left the (convex) box is done.
    const __mmask8 in = _mm256_cmplt_epu32_mask(_mm256_sub_epi32(x, lx), nx) &
                        _mm256_cmplt_epu32_mask(_mm256_sub_epi32(y, ly), ny) &
                        _mm256_cmplt_epu32_mask(_mm256_sub_epi32(z, lz), nz);
    act &= in;
    alive = act;
    if (!act) break;
    n += static_cast<size_t>(__builtin_popcount(act));
    // LocalGrid::slot, lane by lane.
    const __m256i slot = slot8(_mm256_and_si256(x, mx), _mm256_and_si256(y, my), _mm256_and_si256(z, mz),
                               g.brick_bits_x, g.brick_bits_y);
    // The visited bit of each lane's voxel.
    const __m256i word = _mm256_mmask_i32gather_epi32(zero, act, _mm256_srli_epi32(slot, 5),
                                                      reinterpret_cast<const int*>(visited), 4);
    const __m256i bit = _mm256_sllv_epi32(one, _mm256_and_si256(slot, low5));
    __mmask8 fresh = _mm256_mask_testn_epi32_mask(act, word, bit);
    if (!fresh) continue;
    _mm256_store_si256(reinterpret_cast<__m256i*>(slots), slot);
    // Two lanes may reach the same voxel (or word) in this step: re-read the
    // word and keep the slot only if its bit is still clear, without a branch.
    for (; fresh; fresh &= static_cast<__mmask8>(fresh - 1)) {
      const uint32_t s = slots[__builtin_ctz(fresh)];
      const uint32_t w = visited[s >> 5], b = 1u << (s & 31);
      *out = s;
      out += (w & b) == 0;
      visited[s >> 5] = w | b;
    }
  }
  *visits += n;
  return out;
}

}  // namespace mapping
}  // namespace kestrel

#else  // not x86: no AVX-512 to dispatch to

namespace kestrel {
namespace mapping {

bool avx512_available() { return false; }

// Never chosen (avx512_available() is false); defined with the portable walk
// so the interface, and code calling it, stays the same on every target.
uint32_t* trace_rays_avx512(const RayGrid& g, const VoxelKey& o, const RaySetup* rays, int count, uint32_t* out,
                            size_t* visits) {
  for (int i = 0; i < count; ++i) out = trace_ray(g, o, rays[i], out, visits);
  return out;
}

}  // namespace mapping
}  // namespace kestrel

#endif
