// trace_inner_rays_avx512: the sixteen-lane walk for rays whose target voxel
// lies inside the local box -- every retained voxel's ray. Such a walk never
// leaves the box: each axis moves monotonically from the origin voxel to the
// target voxel, both inside the (axis-aligned) box. That drops the per-step
// box test and lets each lane keep its slot as three "dilated" ring
// coordinates (the bits of LocalGrid::slot() that belong to one axis, with
// gaps where the other axes' bits go): a step is then an or/add/and on one
// coordinate (the gaps carry the borrow or carry across), and the slot is
// the three or-ed together, instead of being rebuilt from x, y, z each step.
// The DDA arithmetic (t, dt, tie-breaking) is trace_ray's, lane by lane, so
// each ray visits exactly the same voxels. An axis is exhausted exactly when
// its coordinate reaches the target's (trace_ray counts remaining steps:
// the same thing, as the walk moves towards the target by one per step).
//
// The walk does not mark the visited bitmap itself: it reads it (one gather
// per step), appends the slots whose bit is clear to a small buffer, and a
// scalar loop over the buffer then keeps those still unmarked, marking them.
// Marking inside the walk (a branch or scatter on the gather's result)
// chained each step to the previous step's memory traffic; this way nothing
// in the walk waits for the gather but the buffer's cursor, and most visits
// (voxels already passed by earlier rays) never reach the scalar loop.
#include "ray_tracer.hpp"

#if KESTREL_VOXEL_WINDOW_AVX512

#include <immintrin.h>

// GCC 12 flags the unmasked 512-bit intrinsics' internal undefined operand
// ("__Y may be used uninitialized"): a false positive of its headers.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace kestrel {
namespace mapping {
namespace {

// Axis a's bits of LocalGrid::slot(): ring position p = v & mask, its low
// three bits inside the brick at `inner`, the rest above bit 9 at `brick`.
struct Dilation {
  int inner, brick, mask;
  uint32_t operator()(int v) const {
    const uint32_t p = static_cast<uint32_t>(v & mask);
    return ((p & 7u) << inner) | ((p >> LocalGrid::kBrickBits) << (3 * LocalGrid::kBrickBits + brick));
  }
};

// Appends to `out` the walked slots not marked in `visited` yet, marking
// them. Without a branch: consecutive entries come from different lanes,
// i.e. rays, so their bitmap words differ and the loads overlap.
inline size_t keep_fresh(const uint32_t* walked, size_t count, uint32_t* visited, std::vector<uint32_t>& fresh,
                         size_t used) {
  // Room for all of them; the vector grows rarely (it is kept between scans).
  if (fresh.size() - used < count) fresh.resize(std::max(fresh.size() + fresh.size() / 2, used + count));
  uint32_t* const begin = fresh.data() + used;
  uint32_t* out = begin;
  for (size_t i = 0; i < count; ++i) {
    const uint32_t s = walked[i];
    const uint32_t w = visited[s >> 5], b = 1u << (s & 31);
    *out = s;
    out += (w & b) == 0;
    visited[s >> 5] = w | b;
  }
  return used + static_cast<size_t>(out - begin);
}

// Lane m of v set to x.
__attribute__((target("avx512f"))) inline __m512i set(__m512i v, __mmask16 m, uint32_t x) {
  return _mm512_mask_mov_epi32(v, m, _mm512_set1_epi32(static_cast<int>(x)));
}

// One axis's DDA parameter t of 16 lanes, as two registers of 8 doubles (the
// integer state of the same lanes fills one register of 16).
struct Wide {
  __m512d lo, hi;
};

// Lane m of v set to x. Both halves under their part of the mask: no branch
// on which half holds the lane (the refilled lane is unpredictable).
__attribute__((target("avx512f"))) inline void set(Wide& v, __mmask16 m, double x) {
  const __m512d b = _mm512_set1_pd(x);
  v.lo = _mm512_mask_mov_pd(v.lo, static_cast<__mmask8>(m), b);
  v.hi = _mm512_mask_mov_pd(v.hi, static_cast<__mmask8>(m >> 8), b);
}

// Lanes (of 16) where a <= b.
__attribute__((target("avx512f"))) inline __mmask16 le(const Wide& a, const Wide& b) {
  return _mm512_kunpackb(_mm512_cmp_pd_mask(a.hi, b.hi, _CMP_LE_OQ), _mm512_cmp_pd_mask(a.lo, b.lo, _CMP_LE_OQ));
}

// t = stepped ? (the axis reached the target ? inf : t + dt) : t
__attribute__((target("avx512f"))) inline void advance(Wide& t, const Wide& dt, __mmask16 stepped, __mmask16 ended,
                                                      __m512d inf) {
  t.lo = _mm512_mask_mov_pd(_mm512_mask_add_pd(t.lo, static_cast<__mmask8>(stepped), t.lo, dt.lo),
                            static_cast<__mmask8>(ended), inf);
  t.hi = _mm512_mask_mov_pd(_mm512_mask_add_pd(t.hi, static_cast<__mmask8>(stepped >> 8), t.hi, dt.hi),
                            static_cast<__mmask8>(ended >> 8), inf);
}

// setup_ray's t and dt (the part with divisions) of a lane's next rays,
// set up eight at a time: a ray's six divisions dominated its setup, and
// eight rays share each vector division. Same operations as setup_ray, so
// the same values.
struct Setups {
  alignas(64) double t[3][8];
  alignas(64) double dt[3][8];
  int count = 0, taken = 0;
};

__attribute__((target("avx512f"))) inline void setup8(const Vec3& from, const VoxelKey& o, const VoxelKey* k,
                                                     int count, Setups& s) {
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  for (int a = 0; a < 3; ++a) {
    alignas(32) int32_t ka[8];
    __mmask8 pos = 0, none = 0;  // rays stepping up / not stepping on this axis
    for (int j = 0; j < 8; ++j) {
      ka[j] = j < count ? k[j][a] : o[a];
      pos |= static_cast<__mmask8>((ka[j] > o[a]) << j);
      none |= static_cast<__mmask8>((ka[j] == o[a]) << j);
    }
    const __m512d kd = _mm512_cvtepi32_pd(_mm256_load_si256(reinterpret_cast<const __m256i*>(ka)));
    // max(|k + 0.5 - from|, 1e-12)
    const __m512d ad = _mm512_max_pd(
        _mm512_abs_pd(_mm512_sub_pd(_mm512_add_pd(kd, _mm512_set1_pd(0.5)), _mm512_set1_pd(from[a]))),
        _mm512_set1_pd(1e-12));
    const __m512d num = _mm512_mask_blend_pd(pos, _mm512_set1_pd(from[a] - o[a]), _mm512_set1_pd(o[a] + 1.0 - from[a]));
    _mm512_store_pd(s.t[a], _mm512_mask_blend_pd(none, _mm512_div_pd(num, ad), inf));
    _mm512_store_pd(s.dt[a], _mm512_div_pd(_mm512_set1_pd(1.0), ad));
  }
  s.count = count;
  s.taken = 0;
}

}  // namespace

__attribute__((target("avx512f"))) size_t trace_inner_rays_avx512(
    const RayGrid& g, const Vec3& from, const VoxelKey& o, const VoxelKey* targets, size_t count,
    std::vector<uint32_t>& out, size_t used, size_t* visits) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Sixteen rays in flight: one ray's steps are a chain of dependent
  // compares and selects; the two halves of doubles and the independent
  // lanes give the core work to overlap with that chain (eight lanes left
  // it mostly waiting).
  constexpr int kLanes = 16;
  const Dilation dil[3] = {{0, 0, g.mx}, {3, g.brick_bits_x, g.my}, {6, g.brick_bits_x + g.brick_bits_y, g.mz}};
  // Lane l walks the rays of the l-th sixteenth of `targets` (until it
  // steals part of another lane's, below), one after the other: a lane whose
  // ray ended takes the next one at once, so no lane idles while a long ray
  // of the same batch finishes, and the rays in flight point in different
  // directions (see keep_fresh).
  size_t next[kLanes], last[kLanes];
  const size_t share = (count + kLanes - 1) / kLanes;
  __mmask16 more = 0;
  for (int l = 0; l < kLanes; ++l) {
    next[l] = std::min(count, l * share);
    last[l] = std::min(count, (l + 1) * share);
    if (next[l] < last[l]) more |= static_cast<__mmask16>(1u << l);
  }
  const __m512d inf = _mm512_set1_pd(kInf);
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512(), low5 = _mm512_set1_epi32(31);
  const __m512i mx = _mm512_set1_epi32(static_cast<int>(dil[0](-1))), my = _mm512_set1_epi32(static_cast<int>(dil[1](-1))),
                mz = _mm512_set1_epi32(static_cast<int>(dil[2](-1)));
  Wide tx{inf, inf}, ty = tx, tz = tx;
  Wide dtx{_mm512_setzero_pd(), _mm512_setzero_pd()}, dty = dtx, dtz = dtx;
  __m512i px = zero, py = zero, pz = zero, ex = zero, ey = zero, ez = zero, fx = zero, fy = zero, fz = zero;
  __m512i ix = zero, iy = zero, iz = zero, left = zero;
  // Per lane, the bitmap word last read and its index (none yet).
  __m512i word = zero, word_at = _mm512_set1_epi32(-1);
  uint32_t* const visited = g.visited;
  // The walked slots, a chunk at a time (it stays in the L1 cache).
  constexpr size_t kChunk = 2048;
  alignas(64) uint32_t walked[kChunk + kLanes];
  size_t pending = 0, n = 0;
  Setups setups[kLanes];

  for (;;) {
    // Lanes without voxels left take their next ray (rays of zero steps end at once).
    for (;;) {
      __mmask16 idle = _mm512_cmple_epi32_mask(left, zero);
      // A lane done with its share takes the second half of the largest
      // share left (work stealing): equal shares of rays are not equal
      // shares of steps, and without this the lanes with the longest
      // shares walked on alone at the end (a quarter of all steps had
      // idle lanes). Each lane still walks consecutive targets.
      for (__mmask16 starving = idle & static_cast<__mmask16>(~more); starving && more;
           starving &= static_cast<__mmask16>(starving - 1)) {
        int v = 0;
        for (int u = 1; u < kLanes; ++u)
          if (last[u] - next[u] > last[v] - next[v]) v = u;
        if (last[v] - next[v] < 2) break;
        const int l = __builtin_ctz(starving);
        next[l] = next[v] + (last[v] - next[v]) / 2;
        last[l] = last[v];
        last[v] = next[l];  // the victim's set-up rays beyond this are simply not taken
        setups[l].count = setups[l].taken = 0;
        more |= static_cast<__mmask16>(1u << l);
      }
      idle &= more;
      if (!idle) break;
      const int l = __builtin_ctz(idle);
      const __mmask16 m = static_cast<__mmask16>(1u << l);
      Setups& su = setups[l];
      if (su.taken == su.count)
        setup8(from, o, &targets[next[l]], static_cast<int>(std::min<size_t>(8, last[l] - next[l])), su);
      const int j = su.taken++;
      const VoxelKey& k = targets[next[l]];
      if (++next[l] == last[l]) more &= static_cast<__mmask16>(~m);
      set(tx, m, su.t[0][j]);
      set(ty, m, su.t[1][j]);
      set(tz, m, su.t[2][j]);
      set(dtx, m, su.dt[0][j]);
      set(dty, m, su.dt[1][j]);
      set(dtz, m, su.dt[2][j]);
      const int step[3] = {k.x() > o.x() ? 1 : -1, k.y() > o.y() ? 1 : -1, k.z() > o.z() ? 1 : -1};
      const int steps = std::abs(k.x() - o.x()) + std::abs(k.y() - o.y()) + std::abs(k.z() - o.z());
      px = set(px, m, dil[0](o.x()));
      py = set(py, m, dil[1](o.y()));
      pz = set(pz, m, dil[2](o.z()));
      ex = set(ex, m, dil[0](k.x()));
      ey = set(ey, m, dil[1](k.y()));
      ez = set(ez, m, dil[2](k.z()));
      // +1: set the gaps so the carry crosses them; -1: the borrow crosses zeros by itself.
      fx = set(fx, m, step[0] > 0 ? ~dil[0](-1) : 0u);
      fy = set(fy, m, step[1] > 0 ? ~dil[1](-1) : 0u);
      fz = set(fz, m, step[2] > 0 ? ~dil[2](-1) : 0u);
      ix = set(ix, m, static_cast<uint32_t>(step[0]));
      iy = set(iy, m, static_cast<uint32_t>(step[1]));
      iz = set(iz, m, static_cast<uint32_t>(step[2]));
      left = set(left, m, static_cast<uint32_t>(steps));
    }
    // Lanes whose ray has voxels left to visit (trace_ray's i < steps).
    const __mmask16 act = _mm512_cmpgt_epi32_mask(left, zero);
    if (!act) break;
    n += static_cast<size_t>(__builtin_popcount(act));
    const __m512i slot = _mm512_or_si512(px, _mm512_or_si512(py, pz));
    // Voxels marked before this chunk are not fresh: only the others are
    // buffered. Nothing waits for this load but the buffer's cursor. A lane
    // re-reads its bitmap word only when it stepped into another one (a word
    // covers 4 x 8 voxels of a brick): the gather is the walk's dearest
    // instruction. A kept word may lack bits marked since, which only lets
    // a visited voxel into the buffer, where keep_fresh drops it (bits are
    // never cleared during a scan).
    const __m512i at = _mm512_srli_epi32(slot, 5);
    const __mmask16 moved = _mm512_mask_cmpneq_epi32_mask(act, at, word_at);
    word = _mm512_mask_i32gather_epi32(word, moved, at, reinterpret_cast<const int*>(visited), 4);
    word_at = _mm512_mask_mov_epi32(word_at, moved, at);
    const __mmask16 maybe = _mm512_mask_testn_epi32_mask(act, word, _mm512_sllv_epi32(one, _mm512_and_si512(slot, low5)));
    _mm512_storeu_si512(walked + pending, _mm512_maskz_compress_epi32(maybe, slot));
    pending += static_cast<size_t>(__builtin_popcount(maybe));
    if (pending >= kChunk) {
      used = keep_fresh(walked, pending, visited, out, used);
      pending = 0;
    }
    left = _mm512_sub_epi32(left, one);
    // Step (trace_ray's branch-free axis choice), only in the active lanes.
    // The three comparisons are independent (not masked by one another), so
    // they overlap instead of lengthening the chain from one step to the next.
    const __mmask16 xy = le(tx, ty), xz = le(tx, tz), yz = le(ty, tz);
    const __mmask16 bx = act & xy & xz;
    const __mmask16 by = act & static_cast<__mmask16>(~bx) & yz;
    const __mmask16 bz = act & static_cast<__mmask16>(~(bx | by));
    px = _mm512_mask_and_epi32(px, bx, _mm512_add_epi32(_mm512_or_si512(px, fx), ix), mx);
    py = _mm512_mask_and_epi32(py, by, _mm512_add_epi32(_mm512_or_si512(py, fy), iy), my);
    pz = _mm512_mask_and_epi32(pz, bz, _mm512_add_epi32(_mm512_or_si512(pz, fz), iz), mz);
    advance(tx, dtx, bx, _mm512_mask_cmpeq_epi32_mask(bx, px, ex), inf);
    advance(ty, dty, by, _mm512_mask_cmpeq_epi32_mask(by, py, ey), inf);
    advance(tz, dtz, bz, _mm512_mask_cmpeq_epi32_mask(bz, pz, ez), inf);
  }
  used = keep_fresh(walked, pending, visited, out, used);
  *visits += n;
  return used;
}

}  // namespace mapping
}  // namespace kestrel

#else  // not x86: no AVX-512 to dispatch to

namespace kestrel {
namespace mapping {

// Never chosen (avx512_available() is false); the portable walk, ray by ray.
size_t trace_inner_rays_avx512(const RayGrid& g, const Vec3& from, const VoxelKey& o, const VoxelKey* targets,
                               size_t count, std::vector<uint32_t>& out, size_t used, size_t* visits) {
  for (size_t i = 0; i < count; ++i) {
    const RaySetup ray = setup_ray(from, o, targets[i]);
    const size_t room = static_cast<size_t>(ray.steps) + 1;
    if (out.size() - used < room) out.resize(std::max(out.size() + out.size() / 2, used + room));
    used = static_cast<size_t>(trace_ray(g, o, ray, out.data() + used, visits) - out.data());
  }
  return used;
}

}  // namespace mapping
}  // namespace kestrel

#endif
