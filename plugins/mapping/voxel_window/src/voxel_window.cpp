#include "kestrel/mapping/voxel_window.hpp"

#include "point_binning.hpp"
#include "ray_tracer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>


namespace kestrel {
namespace mapping {
namespace {

// Far target keys are packed into 64 bits, 21 per axis: keys must stay within
// +-2^20 voxels of the map origin (262 km at 25 cm).
constexpr int kKeyBias = 1 << 20;

// Loops over slots scattered across the grid's 36 MiB fetch this many slots
// ahead (prefetch_slot), so that their cache misses overlap.
constexpr size_t kPrefetchAhead = 40;

uint64_t pack(const VoxelKey& k) {
  return (static_cast<uint64_t>(k.x() + kKeyBias) << 42) | (static_cast<uint64_t>(k.y() + kKeyBias) << 21) |
         static_cast<uint64_t>(k.z() + kKeyBias);
}
VoxelKey unpack(uint64_t u) {
  const uint64_t m = (1u << 21) - 1;
  return VoxelKey(static_cast<int>((u >> 42) & m) - kKeyBias, static_cast<int>((u >> 21) & m) - kKeyBias,
                  static_cast<int>(u & m) - kKeyBias);
}

// floor(v) as an int, for |v| < 2^31: truncation rounds towards zero, so
// negative non-integers are one too high. Exactly std::floor's value, in a
// few instructions instead of the portable build's long SSE2 emulation
// (the hot loop of bin_points runs it three times per point).
inline int floor_int(double v) {
  const int t = static_cast<int>(v);
  return t - (static_cast<double>(t) > v);
}

std::string fmt(const Vec3& v) {
  return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + ")";
}

int bits_for(double extent, double resolution) {
  const double n = std::ceil(extent / resolution - 1e-9);
  int bits = LocalGrid::kBrickBits;
  while ((1 << bits) < n) ++bits;
  return bits;
}

Eigen::Vector3i grid_bits(const VoxelWindowConfig& c) {
  c.validate();
  return Eigen::Vector3i(bits_for(c.extent.x(), c.resolution), bits_for(c.extent.y(), c.resolution),
                         bits_for(c.extent.z(), c.resolution));
}

}  // namespace

void VoxelWindowConfig::validate() const {
  auto fail = [](const std::string& msg) { throw std::invalid_argument("voxel_window config: " + msg); };
  if (!(resolution >= 0.01 && resolution <= 10.0)) fail("resolution must be in [0.01, 10] m, got " + std::to_string(resolution));
  if (window_scans < 1 || window_scans > kMaxWindowScans)
    fail("window_scans must be in [1, " + std::to_string(kMaxWindowScans) + "], got " + std::to_string(window_scans));
  if (!(max_range > 0.0 && std::isfinite(max_range))) fail("max_range must be positive, got " + std::to_string(max_range));
  if (!extent.allFinite() || (extent.array() < resolution).any())
    fail("extent (map_extent) must be at least one voxel (resolution) per axis, got " + fmt(extent));
  int total_bits = 0;
  for (int a = 0; a < 3; ++a) {
    const int b = bits_for(extent[a], resolution);
    if (b > 14) fail("extent (map_extent) " + fmt(extent) + " needs more than 16384 voxels of resolution " + std::to_string(resolution) + " m along an axis");
    total_bits += b;
  }
  if (total_bits > 27) fail("extent (map_extent) " + fmt(extent) + " at resolution " + std::to_string(resolution) + " m needs more than 2^27 voxels");
  if (min_hits < 1 || min_hits > window_scans)
    fail("min_hits must be in [1, window_scans = " + std::to_string(window_scans) + "], got " + std::to_string(min_hits));
  if (!(occupied_ratio > 0.0 && occupied_ratio <= 1.0))
    fail("occupied_ratio must be in (0, 1], got " + std::to_string(occupied_ratio));
}

VoxelWindowMap::VoxelWindowMap(const VoxelWindowConfig& config)
    : cfg_(config),
      inv_res_(1.0 / config.resolution),
      grid_(grid_bits(config)),
      history_(config.window_scans, config.min_hits, config.occupied_ratio),
      hist_(grid_.cell_count()),
      stamps_(grid_.cell_count()),
      visited_((grid_.cell_count() + 31) / 32),
      expiry_(static_cast<size_t>(config.window_scans)) {
  clear_all();
}

VoxelKey VoxelWindowMap::key_of(const Vec3& p) const {
  return VoxelKey(floor_int(p.x() * inv_res_), floor_int(p.y() * inv_res_), floor_int(p.z() * inv_res_));
}

void VoxelWindowMap::validate_scan(const Vec3& origin, const std::vector<Vec3f>& points) const {
  if (!origin.allFinite()) throw std::invalid_argument("voxel_window: sensor origin is not finite " + fmt(origin));
  const double limit = (kKeyBias - 4) * cfg_.resolution - cfg_.max_range;
  if (origin.cwiseAbs().maxCoeff() > limit)
    throw std::invalid_argument("voxel_window: sensor origin " + fmt(origin) + " is farther than " +
                                std::to_string(limit) + " m from the map origin");
  if (points.empty()) throw std::invalid_argument("voxel_window: empty scan (no points)");
}

void VoxelWindowMap::insert(const Vec3& origin, const std::vector<Vec3f>& points) {
  validate_scan(origin, points);
  const VoxelKey lo = placement(key_of(origin));
  // Binning checks the points (one pass over the scan instead of two) and
  // writes only scratch: a bad point leaves the map as it was.
  bin_points(origin, points, lo);
  stats_ = InsertStats();
  stats_.points = points.size();
  stats_.retained = hit_keys_.size();
  follow(lo);
  ++now_;
  in_window_ = std::min(in_window_ + 1, static_cast<size_t>(cfg_.window_scans));
  expire_oldest();
  refresh_stale_stamps();
  count_hits();
  trace_rays(origin);
}

void VoxelWindowMap::clear_all() {
  std::fill(hist_.begin(), hist_.end(), VoxelHistory());
  // Stamp everything N scans old: expired, as refresh_stale_stamps() keeps it.
  std::fill(stamps_.begin(), stamps_.end(), static_cast<uint8_t>(now_ - history_.window()));
  for (std::vector<uint32_t>& e : expiry_) e.clear();
  std::fill(std::begin(last_touch_), std::end(last_touch_), 0u);
  occupied_.clear();
  listed_.clear();
  observed_ = 0;
  in_window_ = 0;
}

VoxelKey VoxelWindowMap::placement(const VoxelKey& vehicle) const {
  const Eigen::Vector3i half = grid_.size() / 2;
  if (!placed_) return vehicle - half;
  // Hysteresis: move only once the vehicle is a quarter box from the centre,
  // so the (rare) slab clearing is amortised over many scans.
  VoxelKey new_lo = grid_.lo();
  const VoxelKey centre = grid_.lo() + half;
  for (int a = 0; a < 3; ++a)
    if (std::abs(vehicle[a] - centre[a]) > grid_.size()[a] / 4) new_lo[a] = vehicle[a] - half[a];
  return new_lo;
}

void VoxelWindowMap::follow(const VoxelKey& new_lo) {
  if (!placed_) {
    grid_.set_lo(new_lo);
    placed_ = true;
    return;
  }
  if (new_lo != grid_.lo()) {
    shift_to(new_lo);
    stats_.recentred = true;
  }
}

void VoxelWindowMap::shift_to(const VoxelKey& new_lo) {
  // Ring positions whose global voxel leaves the box, per axis.
  std::vector<uint8_t> leave[3];
  bool everything = false;
  for (int a = 0; a < 3; ++a) {
    const int n = grid_.size()[a];
    leave[a].assign(n, 0);
    int count = 0;
    for (int g = grid_.lo()[a]; g < grid_.lo()[a] + n; ++g)
      if (g < new_lo[a] || g >= new_lo[a] + n) {
        leave[a][grid_.ring(a, g)] = 1;
        ++count;
      }
    everything = everything || count == n;
  }
  grid_.set_lo(new_lo);
  if (everything) {
    clear_all();
    return;
  }
  const uint8_t expired = static_cast<uint8_t>(now_ - history_.window());
  for (uint32_t s = 0; s < hist_.size(); ++s) {
    if (!(leave[0][grid_.slot_x(s)] | leave[1][grid_.slot_y(s)] | leave[2][grid_.slot_z(s)])) continue;
    const VoxelHistory h = current(s);
    if (WindowHistory::observations(h) > 0) {
      --observed_;
      --last_touch_[stamps_[s]];
    }
    if (WindowHistory::listed(h)) unlist(s);
    // The slot now holds a voxel nobody has seen. Expiry entries left for it
    // only cause a harmless re-decision.
    hist_[s] = VoxelHistory();
    stamps_[s] = expired;
  }
}

void VoxelWindowMap::expire_oldest() {
  const unsigned n = history_.window();
  // Voxels last touched N scans ago have just lost their last measurement.
  uint32_t& gone = last_touch_[static_cast<uint8_t>(now_ - n)];
  observed_ -= gone;
  gone = 0;
  // A voxel's decision changes without a new measurement only when one of its
  // measurements expires; only voxels holding hits can then be occupied.
  std::vector<uint32_t>& due = expiry_[now_ % n];
  for (size_t i = 0; i < due.size(); ++i) {
    if (i + kPrefetchAhead < due.size()) prefetch_slot(due[i + kPrefetchAhead]);
    decide(due[i], current(due[i]));
  }
  due.clear();
}

void VoxelWindowMap::refresh_stale_stamps() {
  // Every slot is visited once per 128 scans: an expired stamp (age >= N) is
  // set back to age N before it could wrap round to look recent (age 256).
  constexpr size_t kSweepScans = 128;
  static_assert(kMaxWindowScans + kSweepScans < 256, "an expired stamp must be refreshed before it wraps");
  const size_t chunk = hist_.size() / kSweepScans + 1;
  const unsigned n = history_.window();
  const uint8_t expired = static_cast<uint8_t>(now_ - n);
  const size_t end = std::min(hist_.size(), sweep_next_ + chunk);
  for (size_t s = sweep_next_; s < end; ++s)
    if (WindowHistory::age(stamps_[s], now_) >= n) stamps_[s] = expired;
  sweep_next_ = end == hist_.size() ? 0 : end;
}

void VoxelWindowMap::touch(uint32_t s, bool hit) {
  VoxelHistory h = current(s);
  const bool first_hit = hit && h.hits == 0;
  if (WindowHistory::observations(h) > 0)
    --last_touch_[stamps_[s]];
  else
    ++observed_;
  ++last_touch_[static_cast<uint8_t>(now_)];
  const unsigned n = history_.window();
  if (first_hit) {
    // The voxel's older misses were not scheduled (it held no hit then), yet
    // each one's expiry can now make it occupied.
    for (uint32_t m = h.seen & ~WindowHistory::kListed; m; m &= m - 1) {
      const unsigned age = static_cast<unsigned>(__builtin_ctz(m));
      expiry_[(now_ - age) % n].push_back(s);
    }
  }
  h.seen |= 1u;
  h.hits |= hit ? 1u : 0u;
  hist_[s] = h;
  stamps_[s] = static_cast<uint8_t>(now_);
  if (h.hits != 0) expiry_[now_ % n].push_back(s);
  if (h.hits != 0 || WindowHistory::listed(h)) decide(s, h);
}

void VoxelWindowMap::decide(uint32_t s, VoxelHistory h) {
  const bool occupied = history_.occupied(h);
  if (occupied && !WindowHistory::listed(h))
    list(s);
  else if (!occupied && WindowHistory::listed(h) && !remembered(h))
    unlist(s);
}

void VoxelWindowMap::list(uint32_t s) {
  hist_[s].seen |= WindowHistory::kListed;
  listed_.set(s, static_cast<uint32_t>(occupied_.size()));
  occupied_.push_back(s);
}

void VoxelWindowMap::unlist(uint32_t s) {
  hist_[s].seen &= ~WindowHistory::kListed;
  const uint32_t i = listed_.at(s);
  listed_.erase(s);
  // Swap-remove: the list's order carries no meaning.
  const uint32_t last = occupied_.back();
  occupied_.pop_back();
  if (last != s) {
    occupied_[i] = last;
    listed_.set(last, i);
  }
}

void VoxelWindowMap::bin_points(const Vec3& origin, const std::vector<Vec3f>& points, const VoxelKey& lo) {
  hit_keys_.clear();
  hit_slots_.clear();
  far_keys_.clear();
  // A new scan: nothing retained or passed yet (512 KiB at the default extent).
  std::fill(visited_.begin(), visited_.end(), 0u);
  uint32_t* const visited = visited_.data();
  const double r2max = cfg_.max_range * cfg_.max_range;
  // The box at `lo` (grid_ may still sit elsewhere: follow() comes after).
  // Slots do not depend on where the box sits, only on the ring masks.
  const Eigen::Vector3i size = grid_.size();
  // A point inside the range and the box: its voxel is retained once.
  auto retain = [&](const VoxelKey& k, uint32_t s) {
    const uint32_t bit = 1u << (s & 31);
    if (visited[s >> 5] & bit) return;  // this voxel already retained by an earlier point
    visited[s >> 5] |= bit;             // the rays must not count it free
    hit_slots_.push_back(s);
    hit_keys_.push_back(k);
  };
  // The rule for one point.
  auto bin = [&](size_t i) {
    const Vec3 p = points[i].cast<double>();
    const Vec3 d = p - origin;
    // Summed in this order by bin8_avx512 too.
    const double r2 = (d.x() * d.x() + d.y() * d.y()) + d.z() * d.z();
    if (!(r2 <= r2max)) {
      // A float coordinate squared stays finite in double: only a NaN or
      // infinite coordinate gets here with a non-finite r2.
      if (!std::isfinite(r2))
        throw std::invalid_argument("voxel_window: point " + std::to_string(i) + " of the scan is not finite " +
                                    fmt(p));
      // Like OctoMap's maxrange: free space up to the range limit, no hit.
      far_keys_.push_back(pack(key_of(origin + d * (cfg_.max_range / std::sqrt(r2)))));
      return;
    }
    const VoxelKey k = key_of(p);
    if ((static_cast<unsigned>(k.x() - lo.x()) >= static_cast<unsigned>(size.x())) |
        (static_cast<unsigned>(k.y() - lo.y()) >= static_cast<unsigned>(size.y())) |
        (static_cast<unsigned>(k.z() - lo.z()) >= static_cast<unsigned>(size.z()))) {
      far_keys_.push_back(pack(k));
      return;
    }
    retain(k, grid_.slot(k));
  };
  size_t i = 0;
#if KESTREL_VOXEL_WINDOW_AVX512
  if (avx512_available()) {
    const BinBox box{origin.x(),
                     origin.y(),
                     origin.z(),
                     r2max,
                     inv_res_,
                     lo.x(),
                     lo.y(),
                     lo.z(),
                     static_cast<unsigned>(size.x()),
                     static_cast<unsigned>(size.y()),
                     static_cast<unsigned>(size.z()),
                     grid_.mask().x(),
                     grid_.mask().y(),
                     grid_.mask().z(),
                     __builtin_ctz(static_cast<unsigned>(size.x())) - LocalGrid::kBrickBits,
                     __builtin_ctz(static_cast<unsigned>(size.y())) - LocalGrid::kBrickBits};
    alignas(32) int32_t key[3][8];
    alignas(32) uint32_t slot[8];
    // Points in order, so the retained voxels come out as from the scalar rule.
    for (; i + 8 <= points.size(); i += 8) {
      const unsigned in = bin8_avx512(box, &points[i], key, slot);
      for (unsigned l = 0; l < 8; ++l) {
        if ((in >> l) & 1u)
          retain(VoxelKey(key[0][l], key[1][l], key[2][l]), slot[l]);
        else
          bin(i + l);
      }
    }
  }
#endif
  for (; i < points.size(); ++i) bin(i);
  // One ray per distinct target voxel, also for targets beyond the local map.
  std::sort(far_keys_.begin(), far_keys_.end());
  far_keys_.erase(std::unique(far_keys_.begin(), far_keys_.end()), far_keys_.end());
}

void VoxelWindowMap::count_hits() {
  // Fetching ahead: the retained voxels lie scattered over the grid.
  for (size_t i = 0; i < hit_slots_.size(); ++i) {
    if (i + kPrefetchAhead < hit_slots_.size()) prefetch_slot(hit_slots_[i + kPrefetchAhead]);
    touch(hit_slots_[i], true);
  }
}

void VoxelWindowMap::trace_rays(const Vec3& origin) {
  const Vec3 from = origin * inv_res_;
  const VoxelKey o = key_of(origin);
  const RayGrid g{grid_.lo().x(),
                  grid_.lo().y(),
                  grid_.lo().z(),
                  static_cast<unsigned>(grid_.size().x()),
                  static_cast<unsigned>(grid_.size().y()),
                  static_cast<unsigned>(grid_.size().z()),
                  grid_.mask().x(),
                  grid_.mask().y(),
                  grid_.mask().z(),
                  __builtin_ctz(static_cast<unsigned>(grid_.size().x())) - LocalGrid::kBrickBits,
                  __builtin_ctz(static_cast<unsigned>(grid_.size().y())) - LocalGrid::kBrickBits,
                  grid_.table(0),
                  grid_.table(1),
                  grid_.table(2),
                  visited_.data()};
  const bool vector = avx512_available();
  constexpr int kLanes = 8;
  RaySetup batch[kLanes];
  int batched = 0;
  size_t batch_longest = 0;  // voxels the batch can append at most
  if (fresh_slots_.size() < 4096) fresh_slots_.resize(4096);
  uint32_t* out = fresh_slots_.data();
  size_t visits = 0;
  // Output through a raw cursor; the buffer grows between rays or batches.
  auto reserve = [&](size_t more) {
    const size_t used = static_cast<size_t>(out - fresh_slots_.data());
    if (fresh_slots_.size() - used >= more) return;
    fresh_slots_.resize(fresh_slots_.size() + std::max(fresh_slots_.size() / 2, more));
    out = fresh_slots_.data() + used;
  };
  auto flush = [&] {
    reserve(batch_longest);
    out = trace_rays_avx512(g, o, batch, batched, out, &visits);
    batched = 0;
    batch_longest = 0;
  };
  auto trace = [&](const VoxelKey& k) {
    const RaySetup ray = setup_ray(from, o, k);
    if (!vector) {
      reserve(static_cast<size_t>(ray.steps) + 1);
      out = trace_ray(g, o, ray, out, &visits);
      return;
    }
    batch[batched++] = ray;
    batch_longest += static_cast<size_t>(ray.steps) + 1;
    if (batched == kLanes) flush();
  };
  if (vector) {
    // The retained voxels lie inside the box: their rays take the cheaper walk.
    const size_t used = trace_inner_rays_avx512(g, from, o, hit_keys_.data(), hit_keys_.size(), fresh_slots_,
                                                static_cast<size_t>(out - fresh_slots_.data()), &visits);
    out = fresh_slots_.data() + used;
  } else {
    for (const VoxelKey& k : hit_keys_) trace(k);
  }
  for (uint64_t u : far_keys_) trace(unpack(u));
  if (batched > 0) flush();
  stats_.rays = hit_keys_.size() + far_keys_.size();
  stats_.traversed = visits;
  stats_.free_voxels = static_cast<size_t>(out - fresh_slots_.data());
  count_misses(stats_.free_voxels);
}

void VoxelWindowMap::count_misses(size_t fresh) {
  // touch(s, false) for each voxel the rays counted free. Those are the
  // bits of the visited bitmap that are not retained voxels (the walks mark
  // each voxel they report). They are taken from the bitmap in slot order
  // rather than in the walks' order: the histories and stamps are then read
  // as a stream, brick after brick, instead of at random over 36 MiB.
  uint32_t* const visited = visited_.data();
  for (uint32_t s : hit_slots_) visited[s >> 5] &= ~(1u << (s & 31));
  const unsigned n = history_.window();
  const uint32_t mask = history_.mask();
  const uint8_t now8 = static_cast<uint8_t>(now_);
  std::vector<uint32_t>& due = expiry_[now_ % n];
  VoxelHistory* const hist = hist_.data();
  uint8_t* const stamps = stamps_.data();
  size_t newly_seen = 0;
  const size_t words = visited_.size();
  for (size_t w = 0; w < words; ++w) {
    for (uint32_t bits = visited[w]; bits; bits &= bits - 1) {
      const uint32_t s = static_cast<uint32_t>(w << 5) | static_cast<uint32_t>(__builtin_ctz(bits));
      const uint8_t before = stamps[s];
      stamps[s] = now8;
      VoxelHistory h = WindowHistory::aged(hist[s], WindowHistory::age(before, now8), n, mask);
      // Observed within the window before: its last touch is counted at
      // `before`. A voxel remembered without observations (only the listed
      // flag left) is newly seen, as touch() counts it: its old stamp's count
      // has expired already and must not be taken from again.
      if (WindowHistory::observations(h) > 0)
        --last_touch_[before];
      else
        ++newly_seen;
      h.seen |= 1u;
      hist[s] = h;
      // A miss can unlist a voxel that holds hits, and the expiry of its
      // measurements can change it again; voxels without hits stay free.
      if (h.hits != 0) due.push_back(s);
      if (h.hits != 0 || WindowHistory::listed(h)) decide(s, h);
    }
  }
  observed_ += newly_seen;
  last_touch_[now8] += static_cast<uint32_t>(fresh);
}

std::vector<Vec3f> VoxelWindowMap::occupied_centres() const {
  std::vector<Vec3f> out;
  out.reserve(occupied_.size());
  for (uint32_t s : occupied_) out.push_back(centre_of(grid_.key(s)).cast<float>());
  return out;
}

Occupancy VoxelWindowMap::state(const VoxelKey& key) const {
  if (!placed_ || !grid_.contains(key)) return Occupancy::Unknown;
  const VoxelHistory h = current(grid_.slot(key));
  if (WindowHistory::observations(h) == 0) return remembered(h) ? Occupancy::Occupied : Occupancy::Unknown;
  return history_.occupied(h) ? Occupancy::Occupied : Occupancy::Free;
}

size_t VoxelWindowMap::free_count() const {
  size_t occupied_observed = 0;
  for (const uint32_t s : occupied_) occupied_observed += WindowHistory::observations(current(s)) > 0 ? 1 : 0;
  return observed_ - occupied_observed;
}

std::vector<std::pair<VoxelKey, Occupancy>> VoxelWindowMap::observed_voxels() const {
  std::vector<std::pair<VoxelKey, Occupancy>> out;
  out.reserve(observed_);
  for (uint32_t s = 0; s < hist_.size(); ++s) {
    const VoxelHistory h = current(s);
    if (WindowHistory::observations(h) > 0)
      out.emplace_back(grid_.key(s), history_.occupied(h) ? Occupancy::Occupied : Occupancy::Free);
  }
  return out;
}

void VoxelWindowMap::counts(const VoxelKey& key, int* hits, int* misses) const {
  *hits = *misses = 0;
  if (!placed_ || !grid_.contains(key)) return;
  const VoxelHistory h = current(grid_.slot(key));
  *hits = WindowHistory::hits(h);
  *misses = WindowHistory::observations(h) - *hits;
}

Box VoxelWindowMap::region() const {
  Box b;
  b.min = grid_.lo().cast<double>() * cfg_.resolution;
  b.max = (grid_.lo() + grid_.size()).cast<double>() * cfg_.resolution;
  return b;
}

size_t VoxelWindowMap::memory_bytes() const {
  size_t total = hist_.bytes() + stamps_.bytes() + visited_.bytes() +
                 occupied_.capacity() * sizeof(uint32_t) + fresh_slots_.capacity() * sizeof(uint32_t) +
                 hit_keys_.capacity() * sizeof(VoxelKey) + hit_slots_.capacity() * sizeof(uint32_t) +
                 far_keys_.capacity() * sizeof(uint64_t);
  for (const std::vector<uint32_t>& e : expiry_) total += e.capacity() * sizeof(uint32_t);
  total += listed_.bytes();
  return total;
}

}  // namespace mapping
}  // namespace kestrel
