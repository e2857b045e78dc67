#include "surfel_map.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace kestrel::mars {

void GridSpec::validate() const {
  if (levels < 1 || levels > 8)
    throw std::invalid_argument("surfel grid: levels must be in [1, 8], got " + std::to_string(levels));
  if (!(coarsest_cell > 0.0) || !std::isfinite(coarsest_cell))
    throw std::invalid_argument("surfel grid: coarsest cell size must be > 0");
  if (cells_per_axis < 4 || cells_per_axis > 512 || cells_per_axis % 2 != 0)
    throw std::invalid_argument("surfel grid: cells_per_axis must be even and in [4, 512], got " +
                                std::to_string(cells_per_axis));
}

Eigen::Matrix3d plane_covariance(const Eigen::Matrix3d& cov, double inplane_var) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (!(ev(0) < 0.1 * ev(1))) return cov;       // not a plane: keep the full distribution
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  return cov + inplane_var * (Eigen::Matrix3d::Identity() - n * n.transpose());
}

namespace {
// Cells nest (each level halves the cell size), so a point's integer cell
// coordinates at the finest level, shifted right by the number of levels in
// between (a floor division by a power of two), are its coordinates at every
// coarser level: one floor per axis serves all levels, exactly as floor(x /
// cell_size(l)) would.
struct FinestCell {
  int c[3];
  bool ok;  ///< false: too far out for any level (and for int arithmetic)
};

inline FinestCell finest_cell(double inv_finest, const Eigen::Vector3d& rel) {
  FinestCell f{{0, 0, 0}, true};
  for (int a = 0; a < 3; ++a) {
    const double v = rel[a] * inv_finest;
    if (!(std::abs(v) < 1e6)) {  // the coarsest level spans at most 256 * 128 finest cells each way
      f.ok = false;
      return f;
    }
    const int i = static_cast<int>(v);           // truncation ...
    f.c[a] = i - (static_cast<double>(i) > v);   // ... made a floor
  }
  return f;
}

// Flat index of the cell with signed coordinates (0: the cell just above the
// centre) at `level`, or -1 outside the level's region.
inline int64_t flat_at(const GridSpec& s, int level, int cx, int cy, int cz) {
  const int n = s.cells_per_axis;
  const int ix = cx + n / 2, iy = cy + n / 2, iz = cz + n / 2;
  if (ix < 0 || iy < 0 || iz < 0 || ix >= n || iy >= n || iz >= n) return -1;
  return s.slot(level, ix, iy, iz);
}

// Flat index of a finest-level cell's parent at `level`, or -1 outside the level's region.
inline int64_t flat_cell(const GridSpec& s, int level, const FinestCell& f) {
  const int shift = s.levels - 1 - level;  // arithmetic shifts: floor divisions
  return flat_at(s, level, f.c[0] >> shift, f.c[1] >> shift, f.c[2] >> shift);
}
}  // namespace

ScanSurfelBuilder::ScanSurfelBuilder(const GridSpec& spec) : spec_(spec) { spec_.validate(); }

std::vector<ScanSurfel> ScanSurfelBuilder::build(const Scan& scan, int segments, int min_points, WorkerPool* pool,
                                                 PrebuiltSegments* prebuilt) {
  if (segments < 1) throw std::invalid_argument("scan surfels: segments must be >= 1");
  // Segments already built (while the sweep was fired) are taken as they are.
  const bool pre = prebuilt && prebuilt->segments > 0 && prebuilt->segments <= segments &&
                   prebuilt->points <= scan.points.size() &&
                   prebuilt->surfels.size() == static_cast<size_t>(prebuilt->segments);
  const int first_seg = pre ? prebuilt->segments : 0;
  const size_t first = pre ? prebuilt->points : 0;
  // The points by time segment: a stable counting sort, unless they already
  // come in segment order (a spinning head's sweep does), when each segment
  // is a run of the scan itself and no copy of the order is needed.
  // Blocks of points on the pool, each counting its own segments.
  const size_t n = scan.points.size();
  seg_of_.resize(n);
  constexpr size_t kBlock = 16384;
  const int blocks = static_cast<int>((n - first + kBlock - 1) / kBlock);
  std::vector<int> block_count(static_cast<size_t>(blocks) * segments, 0);
  std::vector<char> block_in_order(static_cast<size_t>(blocks), 1);
  parallel_for(pool, blocks, [&](int b, int) {
    int* count = &block_count[static_cast<size_t>(b) * segments];
    const size_t begin = first + static_cast<size_t>(b) * kBlock, end = std::min(n, begin + kBlock);
    bool in_order = true;
    for (size_t k = begin; k < end; ++k) {
      const int s = segment_of(scan.points[k].time, scan.period, segments);
      seg_of_[k] = s;
      in_order = in_order && (k == begin || s >= seg_of_[k - 1]);
      ++count[s];
    }
    block_in_order[static_cast<size_t>(b)] = in_order;
  });
  std::vector<int> start(static_cast<size_t>(segments) + 1, 0);
  bool in_order = true;
  for (int b = 0; b < blocks; ++b) {
    const size_t begin = first + static_cast<size_t>(b) * kBlock;
    in_order = in_order && block_in_order[static_cast<size_t>(b)] && (b == 0 || seg_of_[begin] >= seg_of_[begin - 1]);
    for (int s = 0; s < segments; ++s) start[s + 1] += block_count[static_cast<size_t>(b) * segments + s];
  }
  if (pre) {
    // The rest must follow the built segments in order, or they do not apply.
    bool follows = in_order;
    for (int s = 0; s < first_seg && follows; ++s) follows = start[s + 1] == 0;
    if (!follows) return build(scan, segments, min_points, pool, nullptr);
    start[static_cast<size_t>(first_seg)] = static_cast<int>(first);
  }
  for (int s = first_seg; s < segments; ++s) start[s + 1] += start[s];
  const int* order = nullptr;  // null: the identity
  if (!in_order) {
    order_.resize(n);
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t k = 0; k < n; ++k) order_[static_cast<size_t>(fill[static_cast<size_t>(seg_of_[k])]++)] = static_cast<int>(k);
    order = order_.data();
  }

  const int threads = pool ? pool->threads() : 1;
  if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(static_cast<size_t>(threads));
  std::vector<std::vector<ScanSurfel>> per_segment(static_cast<size_t>(segments));
  for (int s = 0; s < first_seg; ++s) per_segment[static_cast<size_t>(s)] = std::move(prebuilt->surfels[static_cast<size_t>(s)]);
  auto one = [&](int i, int thread) {
    const int s = first_seg + i;
    build_segment(scan.points.data(), order, start[s], start[s + 1], s, min_points,
                  &scratch_[static_cast<size_t>(thread)], &per_segment[static_cast<size_t>(s)]);
  };
  parallel_for(pool, segments - first_seg, one);
  size_t total = 0;
  for (const auto& v : per_segment) total += v.size();
  std::vector<ScanSurfel> out;
  out.reserve(total);
  for (const auto& v : per_segment) out.insert(out.end(), v.begin(), v.end());
  return out;
}

void ScanSurfelBuilder::build_segment(const LidarPoint* points, const int* order, int begin, int end, int segment,
                                      int min_points, Scratch* g, std::vector<ScanSurfel>* out) const {
  const int L = spec_.levels;
  if (g->index.empty()) {
    const int64_t n = spec_.cells_per_axis;
    g->index.assign(static_cast<size_t>(L * n * n * n), -1);
    g->level_cells.resize(static_cast<size_t>(L));
  }
  g->cells.clear();
  for (auto& ids : g->level_cells) ids.clear();
  g->touched.clear();
  // The cell of (level, signed coordinates), created empty when new.
  auto cell_at = [&](int level, int cx, int cy, int cz) -> int32_t {
    const int64_t f = flat_at(spec_, level, cx, cy, cz);
    int32_t& id = g->index[static_cast<size_t>(f)];
    if (id < 0) {
      id = static_cast<int32_t>(g->cells.size());
      g->cells.push_back(Scratch::Cell{SurfelStats(), level, {cx, cy, cz}});
      g->level_cells[static_cast<size_t>(level)].push_back(id);
      g->touched.push_back(f);
    }
    return id;
  };
  const double inv_finest = 1.0 / spec_.cell_size(L - 1);
  // Each point goes into the finest cell that holds it only ...
  for (int k = begin; k < end; ++k) {
    const LidarPoint& lp = points[static_cast<size_t>(order ? order[k] : k)];
    const Eigen::Vector3d x(lp.x, lp.y, lp.z);
    const FinestCell fc = finest_cell(inv_finest, x);
    if (!fc.ok) continue;
    for (int l = L - 1; l >= 0; --l) {
      const int shift = L - 1 - l;
      const int cx = fc.c[0] >> shift, cy = fc.c[1] >> shift, cz = fc.c[2] >> shift;
      if (flat_at(spec_, l, cx, cy, cz) < 0) continue;  // outside this level's (smaller) region
      g->cells[static_cast<size_t>(cell_at(l, cx, cy, cz))].stats.add(x, lp.time);
      break;
    }
  }
  // ... and the sums are then passed up to the parents, finest level first
  // (a parent's region contains its children's, and the sums are additive).
  for (int l = L - 1; l >= 1; --l) {
    for (const int32_t id : g->level_cells[static_cast<size_t>(l)]) {
      const Scratch::Cell child = g->cells[static_cast<size_t>(id)];
      const int32_t parent = cell_at(l - 1, child.c[0] >> 1, child.c[1] >> 1, child.c[2] >> 1);
      g->cells[static_cast<size_t>(parent)].stats.merge(child.stats);
    }
  }
  for (const Scratch::Cell& cell : g->cells) {
    const SurfelStats& st = cell.stats;
    if (st.count >= min_points) {
      ScanSurfel sf;
      sf.mean = st.mean();
      sf.cov = st.covariance();
      sf.time = st.time_sum / st.count;
      sf.level = cell.level;
      sf.count = static_cast<int>(st.count);
      sf.segment = segment;
      const double c = spec_.cell_size(sf.level);
      sf.match_cov = plane_covariance(sf.cov, c * c);
      out->push_back(sf);
    }
  }
  for (int64_t f : g->touched) g->index[static_cast<size_t>(f)] = -1;
}

LocalSurfelMap::LocalSurfelMap(const GridSpec& spec, int max_keyframes, int min_points)
    : spec_(spec), max_keyframes_(max_keyframes), min_points_(min_points) {
  spec_.validate();
  if (max_keyframes < 1) throw std::invalid_argument("local map: max_keyframes must be >= 1");
  const int64_t n = spec_.cells_per_axis;
  index_.assign(static_cast<size_t>(spec_.levels * n * n * n), -1);
  for (int l = 0; l < spec_.levels; ++l)
    for (int h = 0; h < 2; ++h) {
      Part p;
      p.level = l;
      p.half = h;
      parts_.push_back(std::move(p));
    }
}

struct LocalSurfelMap::Located {
  Eigen::Vector3d rel;
  FinestCell cell;
};

void LocalSurfelMap::insert(const std::vector<const std::vector<Eigen::Vector3f>*>& keyframes,
                            const std::vector<double>& signs, WorkerPool* pool) {
  const double inv_finest = 1.0 / spec_.cell_size(spec_.levels - 1);
  std::vector<Located> located;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    const std::vector<Eigen::Vector3f>& pts = *keyframes[k];
    located.resize(pts.size());
    constexpr size_t kBlock = 8192;
    auto locate = [&](int b, int) {
      for (size_t i = static_cast<size_t>(b) * kBlock; i < std::min(pts.size(), static_cast<size_t>(b + 1) * kBlock);
           ++i) {
        located[i].rel = pts[i].cast<double>() - center_;
        located[i].cell = finest_cell(inv_finest, located[i].rel);
      }
    };
    const int blocks = static_cast<int>((pts.size() + kBlock - 1) / kBlock);
    auto part = [&](int p, int) { insert_part(&parts_[static_cast<size_t>(p)], located, signs[k]); };
    parallel_for(pool, blocks, locate);
    parallel_for(pool, static_cast<int>(parts_.size()), part);
  }
}

void LocalSurfelMap::insert_part(Part* part, const std::vector<Located>& pts, double sign) {
  const int coarse_shift = spec_.levels - 1;
  const int32_t part_bits = static_cast<int32_t>(part - parts_.data()) << kPartShift;
  for (const Located& pt : pts) {
    if (!pt.cell.ok || ((pt.cell.c[0] >> coarse_shift) & 1) != part->half) continue;
    const int64_t f = flat_cell(spec_, part->level, pt.cell);
    if (f < 0) continue;  // outside this level's region
    int32_t& id = index_[static_cast<size_t>(f)];  // the part's own cell: no other thread writes it
    if (id < 0) {
      if (sign < 0) continue;  // removing what was never added (cannot happen after a rebuild)
      id = part_bits | static_cast<int32_t>(part->surfels.size());
      part->surfels.emplace_back();
      part->match.push_back(
          Match{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), Eigen::Matrix3d::Zero()});
      part->touched_flag.push_back(0);
    }
    const size_t i = local_of(id);
    SurfelStats& st = part->surfels[i].stats;
    st.sum += sign * pt.rel;
    st.sum_sq.noalias() += sign * (pt.rel * pt.rel.transpose());
    st.count += sign;
    if (!part->touched_flag[i]) {
      part->touched_flag[i] = 1;
      part->touched.push_back(static_cast<int32_t>(i));
    }
  }
}

void LocalSurfelMap::finalize(Part* part) {
  const double cell = spec_.cell_size(part->level);
  for (const int32_t i : part->touched) {
    MapSurfel& m = part->surfels[static_cast<size_t>(i)];
    part->touched_flag[static_cast<size_t>(i)] = 0;
    if (m.stats.count < 0.5) m.stats = SurfelStats();  // clear rounding residue of removed points
    m.valid = m.stats.count >= min_points_;
    if (m.valid) {
      m.mean = m.stats.mean() + center_;
      m.cov = m.stats.covariance();
      m.match_cov = plane_covariance(m.cov, cell * cell);
    }
    Match& mt = part->match[static_cast<size_t>(i)];
    mt.mean = m.valid ? m.mean : Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    mt.match_cov = m.match_cov;
  }
  part->touched.clear();
}

void LocalSurfelMap::rebuild(const Eigen::Vector3d& new_center, WorkerPool* pool) {
  center_ = new_center;
  std::fill(index_.begin(), index_.end(), -1);
  for (Part& p : parts_) {
    p.surfels.clear();
    p.match.clear();
    p.touched_flag.clear();
    p.touched.clear();
  }
  std::vector<const std::vector<Eigen::Vector3f>*> all;
  for (const auto& kf : keyframes_) all.push_back(&kf);
  insert(all, std::vector<double>(all.size(), +1.0), pool);
  ++rebuilds_;
}

void LocalSurfelMap::add_keyframe(std::vector<Eigen::Vector3f> points_map, const Eigen::Vector3d& sensor_position,
                                  WorkerPool* pool) {
  ++version_;
  // Recentre when the sensor leaves the middle half of the finest level, so
  // the finest detail stays around the sensor. Snapping to the coarsest cell
  // keeps all levels' cell boundaries where they were.
  const double margin = spec_.side(spec_.levels - 1) / 4.0;
  const bool recentre = !have_center_ || (sensor_position - center_).cwiseAbs().maxCoeff() > margin;
  keyframes_.push_back(std::move(points_map));
  std::vector<Eigen::Vector3f> dropped;
  if (static_cast<int>(keyframes_.size()) > max_keyframes_) {
    dropped = std::move(keyframes_.front());
    keyframes_.pop_front();
  }
  if (recentre) {
    have_center_ = true;
    rebuild((sensor_position / spec_.coarsest_cell).array().round().matrix() * spec_.coarsest_cell, pool);
  } else if (dropped.empty()) {
    insert({&keyframes_.back()}, {+1.0}, pool);
  } else {
    insert({&keyframes_.back(), &dropped}, {+1.0, -1.0}, pool);
  }
  parallel_for(pool, static_cast<int>(parts_.size()), [&](int p, int) { finalize(&parts_[static_cast<size_t>(p)]); });
}

int32_t LocalSurfelMap::nearest_id(int level, const Eigen::Vector3d& q) const {
  const int n = spec_.cells_per_axis;
  const double cell = spec_.cell_size(level);
  const Eigen::Vector3d f = (q - center_) / cell + Eigen::Vector3d::Constant(n / 2);
  int base[3], step[3];
  for (int a = 0; a < 3; ++a) {
    const double fl = std::floor(f[a]);
    base[a] = static_cast<int>(fl);
    step[a] = (f[a] - fl) >= 0.5 ? 1 : -1;  // the neighbour on q's side
  }
  int32_t best = -1;
  double best_d2 = cell * cell;  // farther than one cell is no association
  for (int c = 0; c < 8; ++c) {
    const int ix = base[0] + ((c & 1) ? step[0] : 0);
    const int iy = base[1] + ((c & 2) ? step[1] : 0);
    const int iz = base[2] + ((c & 4) ? step[2] : 0);
    if (ix < 0 || iy < 0 || iz < 0 || ix >= n || iy >= n || iz >= n) continue;
    keep_nearer(index_[static_cast<size_t>(spec_.slot(level, ix, iy, iz))], q, &best, &best_d2);
  }
  return best;
}

int32_t LocalSurfelMap::nearest_id_within(int level, const Eigen::Vector3d& q, double radius) const {
  const int n = spec_.cells_per_axis;
  const double cell = spec_.cell_size(level);
  const Eigen::Vector3d f = (q - center_) / cell + Eigen::Vector3d::Constant(n / 2);
  const double reach = radius / cell;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    if (!(std::abs(f[a]) < 1e6)) return -1;
    lo[a] = std::max(0, static_cast<int>(std::floor(f[a] - reach)));
    hi[a] = std::min(n - 1, static_cast<int>(std::floor(f[a] + reach)));
  }
  int32_t best = -1;
  double best_d2 = radius * radius;
  for (int ix = lo[0]; ix <= hi[0]; ++ix)
    for (int iy = lo[1]; iy <= hi[1]; ++iy)
      for (int iz = lo[2]; iz <= hi[2]; ++iz)
        keep_nearer(index_[static_cast<size_t>(spec_.slot(level, ix, iy, iz))], q, &best, &best_d2);
  return best;
}

size_t LocalSurfelMap::valid_surfels() const {
  size_t n = 0;
  for (const Part& p : parts_)
    for (const auto& m : p.surfels) n += m.valid ? 1 : 0;
  return n;
}

}  // namespace kestrel::mars
