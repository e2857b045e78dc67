// The bucket-grid obstacle snapshot (make_grid_obstacle_map): the k-d tree's
// nearest-obstacle answers, cheaper to build and to ask.
//
// The centres are sorted into cubic buckets (counting sort, O(n)). A query
// visits buckets in the order of their box distance from the query's own
// bucket, from a precomputed offset table, and stops once the next bucket's
// lower bound reaches the best squared distance found: every centre not yet
// looked at is then no nearer, so the answer is the true nearest centre, as
// the k-d tree's. The distances are compared in float exactly as nanoflann
// compares them, so both pick the same centre up to ties.
//
// Queries far from every obstacle would walk many empty buckets near the
// start; a squared distance transform over the buckets (Felzenszwalb &
// Huttenlocher's lower envelope, integers, exact) stores per bucket how far
// the nearest non-empty bucket is, and the walk starts there. Most queries
// (a vehicle near walls and above the mapped ground) start within a few
// buckets of a non-empty one, where the walk's first chunks find it anyway:
// the buckets within kNear of one are marked with the grid (a separable
// dilation) and start from gap 0, and the transform is built only by the
// first query elsewhere (std::call_once; any thread may ask). A start
// earlier than the transform's only adds empty buckets to the walk.
//
// The walk's two inner loops (which buckets to open, which centre is
// nearest) run sixteen lanes at a time with AVX-512 where the CPU has it,
// chosen at run time, else as portable code; both give the same answers.
// x86-64 only (the vehicle's computer may be an ARM board: there the portable
// kernels are the only ones).
#if defined(__x86_64__) && defined(__GNUC__)
#define KESTREL_GRID_AVX512 1
#include <immintrin.h>
#endif

// GCC 12 flags the unmasked 512-bit intrinsics' internal undefined operand
// ("__Y may be used uninitialized"): a false positive of its headers.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/obstacle_grid.hpp"

namespace kestrel {
namespace {

// The offset table reaches kReach buckets along each axis.
constexpr int kReach = 16;
constexpr int kReach2 = kReach * kReach;
// Buckets within this many of a non-empty one (on every axis) start their walk at gap 0.
constexpr int kNear = 3;

// A bucket offset from the query's bucket, seen from the query's octant of
// that bucket, and its gap: the squared box distance between that octant
// (half a bucket a side) and the offset bucket, in quarter squared bucket
// edges so that it is an integer. The table is written for the lowest
// octant; a query in the upper half along an axis mirrors the offsets along
// it. Knowing the octant tightens the bounds by up to half a bucket per axis
// over the bucket's own box, which cuts the buckets a walk must look at.
struct Offset {
  int8_t dx, dy, dz;
  int32_t gap;  // sum over axes of (2 x octant-to-bucket distance)^2, in bucket edges
  float root;   // sqrt(gap) / 2: the distance bound in bucket edges
};

// Twice the distance, in bucket edges, from the lower half [0, 1/2] of
// bucket 0 to bucket d along one axis.
int twice_gap_1d(int d) { return d > 0 ? 2 * d - 1 : d < 0 ? -2 * d - 2 : 0; }

// The table holds every offset of gap below kComplete: an offset with
// |d| > kReach on some axis has a gap of at least (2 kReach)^2.
constexpr int kComplete = 4 * kReach2;

struct OffsetTable {
  std::vector<Offset> offsets;     // sorted by gap
  std::vector<int8_t> dx, dy, dz;  // the same, axis by axis (plus 16 of padding for vector loads)
  std::vector<uint32_t> first_at;  // first_at[g]: first offset of gap >= g, g in [0, kComplete]
  OffsetTable() {
    for (int z = -kReach; z <= kReach; ++z)
      for (int y = -kReach; y <= kReach; ++y)
        for (int x = -kReach; x <= kReach; ++x) {
          const int gx = twice_gap_1d(x), gy = twice_gap_1d(y), gz = twice_gap_1d(z);
          const int gap = gx * gx + gy * gy + gz * gz;
          offsets.push_back({static_cast<int8_t>(x), static_cast<int8_t>(y), static_cast<int8_t>(z), gap,
                             0.5f * std::sqrt(static_cast<float>(gap))});
        }
    // Within one gap, nearer buckets first: they likely hold the nearest
    // obstacle, and the bound tightens early.
    std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) {
      if (a.gap != b.gap) return a.gap < b.gap;
      return a.dx * a.dx + a.dy * a.dy + a.dz * a.dz < b.dx * b.dx + b.dy * b.dy + b.dz * b.dz;
    });
    for (const Offset& o : offsets) {
      dx.push_back(o.dx);
      dy.push_back(o.dy);
      dz.push_back(o.dz);
    }
    dx.resize(offsets.size() + 16, 0);
    dy.resize(offsets.size() + 16, 0);
    dz.resize(offsets.size() + 16, 0);
    first_at.assign(kComplete + 1, static_cast<uint32_t>(offsets.size()));
    size_t i = 0;
    for (int g = 0; g <= kComplete; ++g) {
      while (i < offsets.size() && offsets[i].gap < g) ++i;
      first_at[g] = static_cast<uint32_t>(i);
    }
  }
};

// What the walk needs of one query: its bucket (b, and `base` in the padded
// layout), the mirror of each axis (sign) with the padded index steps that
// go with it, the query point and the grid's geometry.
struct Walk {
  int32_t base, step_x, step_y, step_z;
  int32_t b[3], sign[3];
  float q[3], lo[3];
  float edge, slack;
};

// The offsets [first, last) of the table whose bucket holds centres and
// whose box lies nearer to the query than sqrt(best): appends their table
// indices to `hits` and returns how many. Both versions decide alike.
size_t candidates_scalar(const OffsetTable& t, uint32_t first, uint32_t last, const Walk& w, float best,
                         const uint64_t* occupied, uint32_t* hits) {
  size_t n = 0;
  for (uint32_t k = first; k < last; ++k) {
    const int32_t c = w.base + t.dx[k] * w.step_x + t.dy[k] * w.step_y + t.dz[k] * w.step_z;
    if (!(occupied[c >> 6] >> (c & 63) & 1)) continue;
    const int32_t d[3] = {t.dx[k], t.dy[k], t.dz[k]};
    float box2 = 0.0f;
    for (int a = 0; a < 3; ++a) {
      const float lo = w.lo[a] + static_cast<float>(w.b[a] + w.sign[a] * d[a]) * w.edge;
      const float g = std::max(std::max(lo - w.q[a], w.q[a] - lo - w.edge) - w.slack, 0.0f);
      box2 += g * g;
    }
    if (box2 < best) hits[n++] = k;
  }
  return n;
}

#ifdef KESTREL_GRID_AVX512
// The same sixteen offsets at a time (one gather of occupancy words), for
// CPUs with AVX-512. No contraction into fused multiply-adds: the box
// distances must round as in the scalar version.
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
__attribute__((target("avx512f"))) size_t candidates_avx512(const OffsetTable& t, uint32_t first, uint32_t last,
                                                            const Walk& w, float best, const uint64_t* occupied,
                                                            uint32_t* hits) {
  const __m512i base = _mm512_set1_epi32(w.base), sx = _mm512_set1_epi32(w.step_x),
                sy = _mm512_set1_epi32(w.step_y), sz = _mm512_set1_epi32(w.step_z);
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i one = _mm512_set1_epi32(1), low5 = _mm512_set1_epi32(31);
  const __m512 edge = _mm512_set1_ps(w.edge), slack = _mm512_set1_ps(w.slack), zero = _mm512_setzero_ps();
  const __m512 bound = _mm512_set1_ps(best);
  // The occupancy bits as 32-bit words (little-endian: the same bits).
  const int* const words = reinterpret_cast<const int*>(occupied);
  const int8_t* const axis[3] = {t.dx.data(), t.dy.data(), t.dz.data()};
  size_t n = 0;
  for (uint32_t k = first; k < last; k += 16) {
    const __mmask16 in = last - k >= 16 ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << (last - k)) - 1);
    __m512i d[3];
    for (int a = 0; a < 3; ++a)
      d[a] = _mm512_cvtepi8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(axis[a] + k)));
    const __m512i c = _mm512_add_epi32(_mm512_add_epi32(base, _mm512_mullo_epi32(d[0], sx)),
                                       _mm512_add_epi32(_mm512_mullo_epi32(d[1], sy), _mm512_mullo_epi32(d[2], sz)));
    const __m512i word = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), in, _mm512_srli_epi32(c, 5), words, 4);
    __mmask16 m = _mm512_mask_test_epi32_mask(in, _mm512_srlv_epi32(word, _mm512_and_si512(c, low5)), one);
    if (!m) continue;
    __m512 box2 = zero;
    for (int a = 0; a < 3; ++a) {
      const __m512i kc = _mm512_add_epi32(_mm512_set1_epi32(w.b[a]), _mm512_mullo_epi32(_mm512_set1_epi32(w.sign[a]), d[a]));
      const __m512 lo = _mm512_add_ps(_mm512_set1_ps(w.lo[a]), _mm512_mul_ps(_mm512_cvtepi32_ps(kc), edge));
      const __m512 q = _mm512_set1_ps(w.q[a]);
      const __m512 g = _mm512_max_ps(
          _mm512_sub_ps(_mm512_max_ps(_mm512_sub_ps(lo, q), _mm512_sub_ps(_mm512_sub_ps(q, lo), edge)), slack), zero);
      box2 = _mm512_add_ps(box2, _mm512_mul_ps(g, g));
    }
    m = _mm512_mask_cmp_ps_mask(m, box2, bound, _CMP_LT_OQ);
    _mm512_mask_compressstoreu_epi32(hits + n, m, _mm512_add_epi32(iota, _mm512_set1_epi32(static_cast<int>(k))));
    n += static_cast<size_t>(__builtin_popcount(m));
  }
  return n;
}
#pragma GCC pop_options

// The centres, axis by axis.
struct Sites {
  const float *x, *y, *z;
};

// The nearest of centres [first, last) to q if nearer than *best (squared):
// updates *best and *best_i. nanoflann's L2_Simple_Adaptor sum, term by
// term, in float; of equal distances the first centre is kept.
void nearest_scalar(const Sites& s, uint32_t first, uint32_t last, const float q[3], float* best, uint32_t* best_i) {
  float b = *best;
  uint32_t bi = *best_i;
  for (uint32_t i = first; i < last; ++i) {
    const float dx = q[0] - s.x[i], dy = q[1] - s.y[i], dz = q[2] - s.z[i];
    const float d2 = dx * dx + dy * dy + dz * dz;
    const bool nearer = d2 < b;
    bi = nearer ? i : bi;
    b = nearer ? d2 : b;
  }
  *best = b;
  *best_i = bi;
}

#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
// The same sixteen centres at a time (masked loads never touch memory past `last`).
__attribute__((target("avx512f"))) void nearest_avx512(const Sites& s, uint32_t first, uint32_t last,
                                                       const float q[3], float* best, uint32_t* best_i) {
  const __m512 qx = _mm512_set1_ps(q[0]), qy = _mm512_set1_ps(q[1]), qz = _mm512_set1_ps(q[2]);
  for (uint32_t i = first; i < last; i += 16) {
    const __mmask16 in = last - i >= 16 ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << (last - i)) - 1);
    const __m512 dx = _mm512_sub_ps(qx, _mm512_maskz_loadu_ps(in, s.x + i));
    const __m512 dy = _mm512_sub_ps(qy, _mm512_maskz_loadu_ps(in, s.y + i));
    const __m512 dz = _mm512_sub_ps(qz, _mm512_maskz_loadu_ps(in, s.z + i));
    const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
    const __mmask16 nearer = _mm512_mask_cmp_ps_mask(in, d2, _mm512_set1_ps(*best), _CMP_LT_OQ);
    if (!nearer) continue;
    const float m = _mm512_mask_reduce_min_ps(nearer, d2);
    const __mmask16 at = _mm512_mask_cmp_ps_mask(nearer, d2, _mm512_set1_ps(m), _CMP_EQ_OQ);
    *best = m;
    *best_i = i + static_cast<uint32_t>(__builtin_ctz(at));
  }
}
#pragma GCC pop_options
#endif  // KESTREL_GRID_AVX512

// The walk's two inner loops, for this CPU.
struct Kernels {
  size_t (*candidates)(const OffsetTable&, uint32_t, uint32_t, const Walk&, float, const uint64_t*, uint32_t*);
  void (*nearest)(const Sites&, uint32_t, uint32_t, const float[3], float*, uint32_t*);
};
const Kernels kPortable{candidates_scalar, nearest_scalar};
#ifdef KESTREL_GRID_AVX512
const Kernels kAvx512{candidates_avx512, nearest_avx512};
#endif

const Kernels& best_kernels() {
#ifdef KESTREL_GRID_AVX512
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512 ? kAvx512 : kPortable;
#else
  return kPortable;
#endif
}

const OffsetTable& offset_table() {
  static const OffsetTable table;
  return table;
}

// Squared 1D distance transform of f (lower envelope of parabolas), exact in integers.
void distance_1d(const int32_t* f, int n, int32_t* out, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto cross = [&](int q, int r) {
    return (static_cast<double>(f[q] + int64_t(q) * q) - static_cast<double>(f[r] + int64_t(r) * r)) /
           (2.0 * (q - r));
  };
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = cross(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int32_t d = q - v[k];
    out[q] = d * d + f[v[k]];
  }
}

class GridObstacleMap final : public ObstacleMap {
 public:
  GridObstacleMap(std::vector<Vec3f> centres, double resolution, double stamp, const Kernels& kernels)
      : centres_(std::move(centres)), resolution_(resolution), stamp_(stamp), kernels_(kernels) {
    if (!centres_.empty()) build();
  }

  double distance(const Vec3& p) const override {
    uint32_t i;
    return search(p, &i) ? (p - site(i)).norm() : std::numeric_limits<double>::infinity();
  }

  bool nearest(const Vec3& p, Vec3* centre, double* dist) const override {
    uint32_t i;
    if (!search(p, &i)) return false;
    *centre = site(i);
    *dist = (p - *centre).norm();
    return true;
  }

  const std::vector<Vec3f>& centres() const override { return centres_; }
  double resolution() const override { return resolution_; }
  double stamp() const override { return stamp_; }

 private:
  Vec3 site(uint32_t i) const { return Vec3(x_[i], y_[i], z_[i]); }
  size_t bucket_index(int x, int y, int z) const {
    return static_cast<size_t>(x) + static_cast<size_t>(n_[0]) * (static_cast<size_t>(y) + static_cast<size_t>(n_[1]) * z);
  }
  // Index of bucket (x, y, z) in the padded layout of start_ and occupied_.
  size_t padded_index(int x, int y, int z) const {
    return static_cast<size_t>(x + kReach) +
           static_cast<size_t>(m_[0]) * (static_cast<size_t>(y + kReach) + static_cast<size_t>(m_[1]) * (z + kReach));
  }

  void build();
  void build_near();
  void build_gaps() const;
  /// The walk's first gap from bucket b (see gap_).
  int first_gap(size_t b) const {
    if (near_[b]) return 0;
    std::call_once(gaps_built_, [this] { build_gaps(); });
    return gap_[b];
  }
  bool search(const Vec3& p, uint32_t* best_i) const;

  std::vector<Vec3f> centres_;
  double resolution_;
  double stamp_;
  Kernels kernels_;
  double edge_ = 1.0;  // bucket edge, m
  double inv_edge_ = 1.0;
  Vec3 lo_ = Vec3::Zero();  // the grid's lowest corner
  float lo_f_[3] = {0, 0, 0};
  float slack_ = 0.0f;      // rounding allowance of the lower bounds, m
  int n_[3] = {0, 0, 0};
  // occupied_ is laid out with kReach empty buckets of padding
  // on every side (m_ = n_ + 2 kReach): a walk from any bucket of the grid
  // then needs no range test, its offsets being plain index differences.
  int m_[3] = {0, 0, 0};
  std::vector<uint32_t> start_;     // centres of bucket b (bucket_index): [start_[b], start_[b + 1]) of x_, y_, z_
  std::vector<float> x_, y_, z_;    // the centres, bucket by bucket
  std::vector<uint64_t> occupied_;  // bit b: padded bucket b holds a centre
  std::vector<uint8_t> near_;       // per bucket: a non-empty bucket lies within kNear on every axis
  // Per bucket: bucket-to-bucket gap to the nearest non-empty bucket, at
  // most kReach2; built on the first query that needs it (first_gap).
  mutable std::vector<uint16_t> gap_;
  mutable std::once_flag gaps_built_;
};

void GridObstacleMap::build() {
  Eigen::Vector3f lo = centres_[0], hi = centres_[0];
  for (size_t i = 0; i < centres_.size(); ++i) {
    if (!centres_[i].allFinite())
      throw std::invalid_argument("obstacle map: centre " + std::to_string(i) + " is not finite");
    lo = lo.cwiseMin(centres_[i]);
    hi = hi.cwiseMax(centres_[i]);
  }
  // Four voxels a bucket: a face of a bucket holds up to 16 centres, few
  // enough to scan, while a typical query (obstacles 1-5 m away) walks a few
  // hundred buckets. Coarser for large maps so that the grid with its
  // padding stays within 2^22 buckets (a local map of 64 x 64 x 16 m at
  // 25 cm has 4.4e5).
  edge_ = resolution_ > 0.0 && std::isfinite(resolution_) ? 4.0 * resolution_ : 1.0;
  lo_ = lo.cast<double>();
  const Vec3 span = (hi.cast<double>() - lo_).cwiseMax(0.0);
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= std::floor(span[a] / edge_) + 1.0 + 2 * kReach;
    if (cells <= double(1 << 22)) break;
    edge_ *= 2.0;
  }
  inv_edge_ = 1.0 / edge_;
  for (int a = 0; a < 3; ++a) lo_f_[a] = lo[a];
  // Box corners lo + k * edge in float are off by a few ulps of the largest coordinate.
  slack_ = 1e-5f + 1e-6f * std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(std::floor(span[a] * inv_edge_)) + 1;
  for (int a = 0; a < 3; ++a) m_[a] = n_[a] + 2 * kReach;
  const size_t padded = static_cast<size_t>(m_[0]) * m_[1] * m_[2];

  // Counting sort of the centres into their buckets (few and small
  // allocations: fresh pages are what a build mostly pays for).
  const size_t buckets = static_cast<size_t>(n_[0]) * n_[1] * n_[2];
  auto bucket_of = [&](const Vec3f& c) {
    int k[3];
    for (int a = 0; a < 3; ++a) k[a] = std::min(n_[a] - 1, static_cast<int>((c[a] - lo_[a]) * inv_edge_));
    return bucket_index(k[0], k[1], k[2]);
  };
  start_.assign(buckets + 1, 0);
  for (const Vec3f& c : centres_) ++start_[bucket_of(c) + 1];
  for (size_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
  // start_[b] serves as bucket b's fill cursor and ends as start_[b + 1]; shifted back after.
  x_.resize(centres_.size());
  y_.resize(centres_.size());
  z_.resize(centres_.size());
  for (const Vec3f& c : centres_) {
    const uint32_t j = start_[bucket_of(c)]++;
    x_[j] = c.x();
    y_[j] = c.y();
    z_[j] = c.z();
  }
  for (size_t b = buckets; b > 0; --b) start_[b] = start_[b - 1];
  start_[0] = 0;
  occupied_.assign((padded + 63) / 64, 0);
  for (int z = 0; z < n_[2]; ++z)
    for (int y = 0; y < n_[1]; ++y)
      for (int x = 0; x < n_[0]; ++x) {
        const size_t b = bucket_index(x, y, z), pb = padded_index(x, y, z);
        if (start_[b + 1] > start_[b]) occupied_[pb >> 6] |= uint64_t(1) << (pb & 63);
      }
  build_near();
}

void GridObstacleMap::build_near() {
  const size_t buckets = static_cast<size_t>(n_[0]) * n_[1] * n_[2];
  near_.resize(buckets);
  for (size_t b = 0; b < buckets; ++b) near_[b] = start_[b + 1] > start_[b];
  // The box dilation, one axis at a time: a bucket is marked when its line
  // holds a marked one within kNear (a sliding count over the line).
  const size_t stride[3] = {1, static_cast<size_t>(n_[0]), static_cast<size_t>(n_[0]) * n_[1]};
  std::vector<uint8_t> line;
  for (int a = 0; a < 3; ++a) {
    const int n = n_[a];
    if (n == 1) continue;
    line.resize(static_cast<size_t>(n));
    const int u = a == 0 ? 1 : 0, w = a == 2 ? 1 : 2;
    for (int j = 0; j < n_[w]; ++j)
      for (int i = 0; i < n_[u]; ++i) {
        const size_t b0 = i * stride[u] + j * stride[w];
        for (int t = 0; t < n; ++t) line[static_cast<size_t>(t)] = near_[b0 + t * stride[a]];
        int count = 0;  // marked buckets in [t - kNear, t + kNear]
        for (int t = 0; t < std::min(n, kNear); ++t) count += line[static_cast<size_t>(t)];
        for (int t = 0; t < n; ++t) {
          if (t + kNear < n) count += line[static_cast<size_t>(t + kNear)];
          if (t - kNear - 1 >= 0) count -= line[static_cast<size_t>(t - kNear - 1)];
          near_[b0 + t * stride[a]] = count > 0;
        }
      }
  }
}

void GridObstacleMap::build_gaps() const {
  // The bucket-to-bucket gap sum max(|d| - 1, 0)^2 from bucket b to the
  // nearest non-empty bucket is the squared Euclidean distance from b to the
  // non-empty buckets grown by one bucket each way (the 3x3x3
  // neighbourhood takes the -1 of every axis): the separable exact
  // transform of that set. An octant's gap to a bucket (the walk's unit) is
  // at least 4 times the bucket-to-bucket one.
  const size_t buckets = static_cast<size_t>(n_[0]) * n_[1] * n_[2];
  // Far enough to stand for "no bucket on this line" without overflow.
  constexpr int32_t kFar = int32_t(1) << 28;
  // Scratch kept per thread between builds: fresh pages cost more than the transform.
  thread_local std::vector<int32_t> d;
  d.assign(buckets, kFar);
  for (int z = 0; z < n_[2]; ++z)
    for (int y = 0; y < n_[1]; ++y)
      for (int x = 0; x < n_[0]; ++x) {
        const size_t b = bucket_index(x, y, z);
        if (start_[b + 1] == start_[b]) continue;
        for (int gz = std::max(z - 1, 0); gz <= std::min(z + 1, n_[2] - 1); ++gz)
          for (int gy = std::max(y - 1, 0); gy <= std::min(y + 1, n_[1] - 1); ++gy)
            for (int gx = std::max(x - 1, 0); gx <= std::min(x + 1, n_[0] - 1); ++gx) d[bucket_index(gx, gy, gz)] = 0;
      }
  const int longest = std::max(n_[0], std::max(n_[1], n_[2]));
  std::vector<int32_t> f(longest), out(longest);
  std::vector<int> v(longest);
  std::vector<double> zs(longest + 1);
  const size_t stride[3] = {1, static_cast<size_t>(n_[0]), static_cast<size_t>(n_[0]) * n_[1]};
  for (int a = 0; a < 3; ++a) {
    const int n = n_[a];
    if (n == 1) continue;
    // Every line along axis a, by its start (coordinate 0 on a) over the other two axes.
    const int u = a == 0 ? 1 : 0, w = a == 2 ? 1 : 2;
    for (int j = 0; j < n_[w]; ++j)
      for (int i = 0; i < n_[u]; ++i) {
        const size_t b0 = i * stride[u] + j * stride[w];
        for (int t = 0; t < n; ++t) f[t] = d[b0 + t * stride[a]];
        distance_1d(f.data(), n, out.data(), v.data(), zs.data());
        for (int t = 0; t < n; ++t) d[b0 + t * stride[a]] = std::min(out[t], kFar);
      }
  }
  gap_.resize(buckets);
  for (size_t b = 0; b < buckets; ++b) gap_[b] = static_cast<uint16_t>(std::min(d[b], kReach2));
}

bool GridObstacleMap::search(const Vec3& p, uint32_t* best_i) const {
  if (centres_.empty()) return false;
  // A non-finite query has no bucket; any centre is as near (NaN or infinitely far).
  if (!p.allFinite()) {
    *best_i = 0;
    return true;
  }
  // The query as the k-d tree takes it.
  const float q[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  // A query outside the grid's box starts from its projection p' onto the
  // box: for any point x of the box |p - x|^2 >= |p' - x|^2 + |p - p'|^2.
  double outside2 = 0.0;
  int b[3];
  bool upper[3];  // the query's octant of its bucket
  for (int a = 0; a < 3; ++a) {
    const double hi = lo_[a] + n_[a] * edge_;
    const double c = std::min(std::max(p[a], lo_[a]), hi);
    outside2 += (p[a] - c) * (p[a] - c);
    const double u = (c - lo_[a]) * inv_edge_;
    b[a] = std::min(n_[a] - 1, std::max(0, static_cast<int>(u)));
    upper[a] = u - b[a] >= 0.5;
  }
  const OffsetTable& table = offset_table();
  const int gap0 = 4 * first_gap(bucket_index(b[0], b[1], b[2]));
  float best = std::numeric_limits<float>::infinity();
  *best_i = 0;
  // Lower bounds are lowered by `slack`: a few float rounding errors of the
  // query's and the centres' coordinates (the distances are compared in float).
  const float slack = slack_ + 2.4e-7f * static_cast<float>(p.cwiseAbs().maxCoeff());
  const float edge = static_cast<float>(edge_);
  const float outside = static_cast<float>(outside2 * (1.0 - 1e-6));
  const Offset* const offsets = table.offsets.data();
  // Index steps of the (mirrored) axes in the padded layout.
  const int sx = upper[0] ? -1 : 1, sy = upper[1] ? -1 : 1, sz = upper[2] ? -1 : 1;
  const Walk walk{static_cast<int32_t>(padded_index(b[0], b[1], b[2])),
                  sx,
                  sy * m_[0],
                  sz * m_[0] * m_[1],
                  {b[0], b[1], b[2]},
                  {sx, sy, sz},
                  {q[0], q[1], q[2]},
                  {lo_f_[0], lo_f_[1], lo_f_[2]},
                  edge,
                  slack};
  // The walk, sixteen offsets at a time. The gaps increase along the table,
  // so when the first offset of a chunk is bounded out, so is the rest.
  constexpr uint32_t kChunk = 16;
  uint32_t hits[kChunk];
  uint32_t bi = 0;
  const Sites sites{x_.data(), y_.data(), z_.data()};
  for (uint32_t k = table.first_at[gap0], end = table.first_at[kComplete]; k < end; k += kChunk) {
    const float r = std::max(offsets[k].root * edge - slack, 0.0f);
    if (r * r + outside >= best) break;
    const size_t n_hits = kernels_.candidates(table, k, std::min(end, k + kChunk), walk, best, occupied_.data(), hits);
    for (size_t h = 0; h < n_hits; ++h) {
      const Offset& o = offsets[hits[h]];
      const size_t cb = bucket_index(b[0] + sx * o.dx, b[1] + sy * o.dy, b[2] + sz * o.dz);
      kernels_.nearest(sites, start_[cb], start_[cb + 1], q, &best, &bi);
    }
  }
  *best_i = bi;
  // Done unless the nearest obstacle may lie beyond the table, whose gaps
  // are complete below kComplete only (a walk bounded out above is done:
  // its bound was at most this one).
  const float r = std::max(static_cast<float>(kReach) * edge - slack, 0.0f);
  if (r * r + outside >= best) return true;
  kernels_.nearest(sites, 0, static_cast<uint32_t>(x_.size()), q, &best, best_i);
  return true;
}

}  // namespace

ObstacleMapPtr make_grid_obstacle_map(std::vector<Vec3f> centres, double resolution, double stamp) {
  return std::make_shared<GridObstacleMap>(std::move(centres), resolution, stamp, best_kernels());
}

namespace detail {
ObstacleMapPtr make_portable_grid_obstacle_map(std::vector<Vec3f> centres, double resolution, double stamp) {
  return std::make_shared<GridObstacleMap>(std::move(centres), resolution, stamp, kPortable);
}
}  // namespace detail

}  // namespace kestrel
