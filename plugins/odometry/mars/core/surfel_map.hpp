#pragma once
// Multi-resolution surfel maps (MARS, Quenzel & Behnke 2021): the normal
// distribution (mean, covariance, count) of the points falling into each
// cell of a sparse uniform voxel grid, at several levels. Each finer level
// halves both the cell size and the side length of the region it covers, so
// every level has the same number of cells per axis and detail is highest
// near the map's centre (the sensor). Cells are indexed through a dense
// array per level: lookups are O(1) and memory is fixed by the grid.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "kestrel/types.hpp"
#include "kestrel/worker_pool.hpp"

namespace kestrel::mars {

/// Geometry shared by scan and map grids.
struct GridSpec {
  int levels = 3;             ///< number of resolutions
  double coarsest_cell = 1.0; ///< m, cell side at level 0
  int cells_per_axis = 64;    ///< cells per axis on every level (even)

  double cell_size(int level) const { return coarsest_cell / static_cast<double>(1 << level); }
  /// Slot of cell (ix, iy, iz) of `level` (each in [0, cells_per_axis)) in a
  /// dense array of levels * cells_per_axis^3. Cells are stored in 2x2x2
  /// bricks: the cells around a point (association) and the cells a scan
  /// line crosses (floors as well as walls) share cache lines.
  int64_t slot(int level, int ix, int iy, int iz) const {
    const int64_t h = cells_per_axis / 2;  // bricks per axis
    const int64_t brick = ((static_cast<int64_t>(level) * h + (ix >> 1)) * h + (iy >> 1)) * h + (iz >> 1);
    return brick * 8 + ((ix & 1) << 2) + ((iy & 1) << 1) + (iz & 1);
  }
  double side(int level) const { return cell_size(level) * cells_per_axis; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// GICP-style plane model for surfel matching: a planar surfel (smallest
/// eigenvalue well below the middle one) gets `inplane_var` added along its
/// plane, so it constrains the normal direction only. Without this, the scan
/// surfel means on a floor follow the LiDAR's rings, which move with the
/// sensor, and the in-plane residuals pull the estimate back (drift).
Eigen::Matrix3d plane_covariance(const Eigen::Matrix3d& cov, double inplane_var);

/// Running sums of one cell: enough for mean and covariance, and additive
/// so that a keyframe can be removed again exactly.
struct SurfelStats {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  double count = 0.0;
  double time_sum = 0.0;  ///< scans only: sum of point times

  void merge(const SurfelStats& o) {
    sum += o.sum;
    sum_sq += o.sum_sq;
    count += o.count;
    time_sum += o.time_sum;
  }
  void add(const Eigen::Vector3d& x, double t = 0.0) {
    sum += x;
    sum_sq.noalias() += x * x.transpose();
    count += 1.0;
    time_sum += t;
  }
  Eigen::Vector3d mean() const { return sum / count; }
  /// Maximum-likelihood covariance (divides by n), as the surfel's normal distribution.
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d m = mean();
    return sum_sq / count - m * m.transpose();
  }
};

/// A finished surfel of a scan, in the sensor frame at the sweep.
struct ScanSurfel {
  Eigen::Vector3d mean;
  Eigen::Matrix3d cov;        ///< sample covariance
  Eigen::Matrix3d match_cov;  ///< plane_covariance(cov), used in the residuals
  double time;    ///< mean point time, s since the scan's stamp
  int level;
  int count;
  int segment;    ///< intra-scan time segment
};

/// The surfels of a sweep's first segments, built while the sweep was still
/// being fired (sweep_stream.hpp): segments [0, segments) are done, and
/// made of the points [0, points), in segment order.
struct PrebuiltSegments {
  int segments = 0;
  size_t points = 0;
  std::vector<std::vector<ScanSurfel>> surfels;  ///< per done segment
};

/// Builds the surfels of one scan in the sensor frame. The sweep is split
/// into `segments` time slices with their own surfels, so that every surfel
/// spans only a short time and can be placed on the spline at its own time.
/// A point is summed into the finest cell that holds it only; coarser cells
/// then receive their children's sums (exact: the statistics are additive),
/// so each point costs one cell update instead of one per level.
class ScanSurfelBuilder {
 public:
  explicit ScanSurfelBuilder(const GridSpec& spec);
  /// Surfels with at least min_points points, grouped by segment (ascending).
  /// With a pool, the segments are built in parallel; the result is the same.
  /// With `prebuilt` (taken from it), only the other segments are built; if
  /// the scan does not continue it in segment order, it is ignored.
  std::vector<ScanSurfel> build(const Scan& scan, int segments, int min_points, WorkerPool* pool = nullptr,
                                PrebuiltSegments* prebuilt = nullptr);

  /// The time segment of a point, as build() assigns it.
  static int segment_of(float time, double period, int segments) {
    const double p = period > 0.0 ? period : 0.1;
    const int s = static_cast<int>(std::floor(time / p * segments));
    return std::min(std::max(s, 0), segments - 1);
  }
  /// One thread's grid: a segment is built in it, then it is emptied again.
  struct Scratch {
    struct Cell {
      SurfelStats stats;
      int level;
      int c[3];  ///< signed cell coordinates at its level (0: the cell just above the centre)
    };
    std::vector<int32_t> index;  // per level, N^3 entries, -1 = empty
    std::vector<Cell> cells;                        // of the segment being built
    std::vector<std::vector<int32_t>> level_cells;  // cells ids by level
    std::vector<int64_t> touched;
  };
  /// The surfels of one segment, made of points[order[k]] (or points[k]
  /// without an order) for k in [begin, end), appended to out. Const: any
  /// thread may build with its own scratch.
  void build_segment(const LidarPoint* points, const int* order, int begin, int end, int segment, int min_points,
                     Scratch* g, std::vector<ScanSurfel>* out) const;

 private:
  GridSpec spec_;
  std::vector<Scratch> scratch_;  // one per pool thread, grids allocated on first use
  std::vector<int> seg_of_, order_;  // per point: its segment; the points by segment (kept between sweeps)
};

/// A map surfel ready for association: mean and covariance in the map frame.
struct MapSurfel {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d match_cov = Eigen::Matrix3d::Zero();  ///< plane_covariance(cov)
  SurfelStats stats;  // relative to the level's centre
  bool valid = false;
};

/// The local surfel map: the union of the last few keyframes' points, in the
/// map frame, on a multi-resolution grid centred near the sensor. Keyframes
/// are added and the oldest removed by exact subtraction; when the sensor
/// strays from the centre the grid is recentred and rebuilt (egocentric).
class LocalSurfelMap {
 public:
  LocalSurfelMap(const GridSpec& spec, int max_keyframes, int min_points);

  /// Adds a keyframe's (deskewed) points, in the map frame, seen from sensor_position.
  /// With a pool, the touched surfels' statistics are finished in parallel (same result).
  void add_keyframe(std::vector<Eigen::Vector3f> points_map, const Eigen::Vector3d& sensor_position,
                    WorkerPool* pool = nullptr);
  /// The surfel nearest to q at `level` among the 8 cells around q, or nullptr.
  const MapSurfel* nearest(int level, const Eigen::Vector3d& q) const {
    const int32_t id = nearest_id(level, q);
    return id < 0 ? nullptr : &surfel(id);
  }
  /// Same as an index for surfel(), or -1. Indices stay valid until version() changes.
  int32_t nearest_id(int level, const Eigen::Vector3d& q) const;
  /// The surfel nearest to q at `level` within `radius` (every cell that
  /// reaches), or -1: the wider search of the coarse alignment (coarse_align.hpp).
  int32_t nearest_id_within(int level, const Eigen::Vector3d& q, double radius) const;
  const MapSurfel& surfel(int32_t id) const { return parts_[part_of(id)].surfels[local_of(id)]; }
  /// What association needs of a valid surfel, side by side: nearest_id has
  /// just read the mean, so the match covariance is (nearly) in cache too,
  /// where the full MapSurfel would cost two more cache misses.
  struct Match {
    Eigen::Vector3d mean;       ///< infinity if the surfel is not valid (never nearest)
    Eigen::Matrix3d match_cov;
  };
  const Match& match(int32_t id) const { return parts_[part_of(id)].match[local_of(id)]; }
  /// Changes whenever a keyframe is added (surfels moved, indices reassigned).
  uint64_t version() const { return version_; }

  int keyframes() const { return static_cast<int>(keyframes_.size()); }
  const Eigen::Vector3d& center() const { return center_; }
  size_t valid_surfels() const;
  int rebuilds() const { return rebuilds_; }

 private:
  /// The surfels of one level whose coarsest-level cell has an even (half 0)
  /// or odd (half 1) x index. A cell belongs to exactly one part and takes
  /// only that part's points, so a keyframe is inserted one part per thread,
  /// each surfel still summing its points in the order one thread would.
  struct Part {
    int level = 0, half = 0;
    std::vector<MapSurfel> surfels;
    std::vector<Match> match;
    std::vector<uint8_t> touched_flag;
    std::vector<int32_t> touched;  ///< local indices, since the last finalize
  };
  /// A point of a keyframe, relative to the centre, with its finest cell.
  struct Located;
  // An id is (part << kPartShift) | index in the part.
  static constexpr int kPartShift = 27;
  static size_t part_of(int32_t id) { return static_cast<size_t>(id >> kPartShift); }
  static size_t local_of(int32_t id) { return static_cast<size_t>(id & ((int32_t{1} << kPartShift) - 1)); }

  /// Adds (sign +1) or removes (-1) each keyframe's points, in order, part by part on the pool.
  void insert(const std::vector<const std::vector<Eigen::Vector3f>*>& keyframes, const std::vector<double>& signs,
              WorkerPool* pool);
  void insert_part(Part* part, const std::vector<Located>& pts, double sign);
  void rebuild(const Eigen::Vector3d& new_center, WorkerPool* pool);
  void finalize(Part* part);  ///< mean, covariance and validity of the part's touched surfels
  /// Makes `id` the best if its surfel is nearer q than *best_d2 (an invalid one never is).
  void keep_nearer(int32_t id, const Eigen::Vector3d& q, int32_t* best, double* best_d2) const {
    if (id < 0) return;
    const double d2 = (match(id).mean - q).squaredNorm();  // infinite if invalid
    if (d2 < *best_d2) {
      *best_d2 = d2;
      *best = id;
    }
  }

  GridSpec spec_;
  int max_keyframes_, min_points_;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  bool have_center_ = false;
  std::vector<int32_t> index_;  // levels * N^3
  std::vector<Part> parts_;     // 2 per level
  std::deque<std::vector<Eigen::Vector3f>> keyframes_;
  int rebuilds_ = 0;
  uint64_t version_ = 0;
};

}  // namespace kestrel::mars
