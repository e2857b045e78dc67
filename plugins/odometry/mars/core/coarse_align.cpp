#include "coarse_align.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace kestrel::mars {

namespace {

using Mat6d = Eigen::Matrix<double, 6, 6>;
using Vec6d = Eigen::Matrix<double, 6, 1>;

/// A direction is frozen only when far weaker than the degeneracy flag's
/// threshold: a street is weak along its axis (eigenvalue ratio about 0.02
/// on KITTI) yet still tells where along it the sweep belongs.
constexpr double kRemapRatio = 0.1;
/// In flight: a correction the second level finds below these is within
/// its own bias, and the prediction is kept (see coarse_align()).
constexpr double kSuspectShift = 0.1;              ///< of the coarsest cell
constexpr double kSuspectTurn = 1.0 * M_PI / 180;  ///< rad
/// The same on the coarsest level itself, above its bias (its 99th
/// percentile on indoor_gate: 0.33 m, 0.9 deg).
constexpr double kSuspectFarShift = 0.4;              ///< of the coarsest cell
constexpr double kSuspectFarTurn = 3.0 * M_PI / 180;  ///< rad
/// ... and above them, the full alignment replaces the prediction only if
/// it fits the sweep this much better: where the prediction was right, both
/// fit about alike (the finer levels undo the coarse level's bias).
constexpr double kBetterFit = 1.2;
/// Steps of the quick look: a real prediction error shows in the first
/// (Gauss-Newton takes most of it at once), the level's bias creeps.
constexpr int kQuickSteps = 3;
constexpr size_t kQuickSurfels = 400;  ///< about as many coarsest-level surfels the quick look uses

/// A scan surfel placed in the map frame by the spline (before the correction).
struct Placed {
  Eigen::Vector3d x;
  Eigen::Matrix3d cov;  ///< match covariance, map frame
};

struct Normal {
  Mat6d H = Mat6d::Zero();
  Vec6d g = Vec6d::Zero();
  int n = 0;
  double weight = 0.0;  ///< sum of the robust weights: how much of the sweep fits
};

/// The normal equations of one step at `level`, for correction (R, t) about
/// `pivot`: y = R (x - pivot) + pivot + t, perturbed on the left about the pivot.
Normal linearise(const std::vector<Placed>& surfels, const LocalSurfelMap& map, int level, double radius,
                 double widen, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector3d& pivot,
                 const MarsConfig& cfg, WorkerPool* pool) {
  constexpr int kBlock = 256;
  const int blocks = static_cast<int>((surfels.size() + kBlock - 1) / kBlock);
  std::vector<Normal> part(static_cast<size_t>(blocks));
  const double c2 = cfg.loss_scale * cfg.loss_scale;
  const double floor2 = cfg.surfel_noise_floor * cfg.surfel_noise_floor;
  const bool wide = radius > cfg.grid.cell_size(level) * 1.0001;
  parallel_for(pool, blocks, [&](int b, int) {
    Normal& N = part[static_cast<size_t>(b)];
    const size_t end = std::min(surfels.size(), static_cast<size_t>(b + 1) * kBlock);
    for (size_t k = static_cast<size_t>(b) * kBlock; k < end; ++k) {
      const Placed& s = surfels[k];
      const Eigen::Vector3d a = R * (s.x - pivot);
      const Eigen::Vector3d y = a + pivot + t;
      const int32_t id = wide ? map.nearest_id_within(level, y, radius) : map.nearest_id(level, y);
      if (id < 0) continue;
      const LocalSurfelMap::Match& m = map.match(id);
      const Eigen::Matrix3d sigma =
          m.match_cov + R * s.cov * R.transpose() + Eigen::Matrix3d::Identity() * (widen * widen + 2.0 * floor2);
      const Eigen::Matrix3d omega = sigma.inverse();
      const Eigen::Vector3d e = y - m.mean;
      const double d2 = e.dot(omega * e);
      const double w = cfg.loss == RobustLoss::None ? 1.0 : c2 / (c2 + d2);  // Cauchy (IRLS)
      Eigen::Matrix<double, 3, 6> D;
      D.block<3, 3>(0, 0) = -hat<double>(a);
      D.block<3, 3>(0, 3).setIdentity();
      const Eigen::Matrix<double, 6, 3> DtW = D.transpose() * (w * omega);
      N.H.noalias() += DtW * D;
      N.g.noalias() += DtW * e;
      ++N.n;
      N.weight += w;
    }
  });
  Normal sum;
  for (const Normal& N : part) {  // in block order: the same sum for any pool
    sum.H += N.H;
    sum.g += N.g;
    sum.n += N.n;
    sum.weight += N.weight;
  }
  return sum;
}

}  // namespace

CoarseAlignment coarse_align(const UniformSpline& spline, const WindowScan& scan, const LocalSurfelMap& map,
                             const MarsConfig& cfg, bool every_level, WorkerPool* pool) {
  CoarseAlignment out;
  const GridSpec& grid = cfg.grid;
  if (cfg.basin_steps <= 0 || scan.surfels.empty()) return out;
  // The surfels at their segments' poses on the spline, grouped by level;
  // `stride` > 1 takes every stride-th surfel of `only_level` alone.
  const int segments = static_cast<int>(scan.segment_time.size());
  std::vector<SplineSample<double>> seg_pose(static_cast<size_t>(segments));
  for (int seg = 0; seg < segments; ++seg)
    if (scan.segment_begin[seg + 1] != scan.segment_begin[seg]) seg_pose[static_cast<size_t>(seg)] = spline.sample(scan.segment_time[seg]);
  auto place = [&](int only_level, size_t stride) {
    std::vector<std::vector<Placed>> by_level(static_cast<size_t>(grid.levels));
    size_t seen = 0;
    for (int seg = 0; seg < segments; ++seg) {
      if (scan.segment_begin[seg + 1] == scan.segment_begin[seg]) continue;
      const SplineSample<double>& at = seg_pose[static_cast<size_t>(seg)];
      const Eigen::Matrix3d R0 = at.q.normalized().toRotationMatrix();
      for (int k = scan.segment_begin[seg]; k < scan.segment_begin[seg + 1]; ++k) {
        const ScanSurfel& sf = scan.surfels[static_cast<size_t>(k)];
        if (only_level >= 0 && (sf.level != only_level || seen++ % stride != 0)) continue;
        by_level[static_cast<size_t>(sf.level)].push_back({R0 * sf.mean + at.p, R0 * sf.match_cov * R0.transpose()});
      }
    }
    return by_level;
  };
  const SplineSample<double> end = spline.sample(scan.stamp + scan.period);
  const Eigen::Vector3d pivot = end.p;  // rotations about the sensor: the best conditioned
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  // Gauss-Newton steps on one level until they are far below its resolution.
  auto align_level = [&](int level, double radius, int max_steps, const std::vector<Placed>& surfels) {
    const double cell = grid.cell_size(level);
    if (surfels.size() < 6) return;
    for (int step = 0; step < max_steps; ++step) {
      const Normal N = linearise(surfels, map, level, radius, 0.5 * cell, R, t, pivot, cfg, pool);
      ++out.steps;
      out.associations = N.n;
      out.fit = N.weight;
      if (N.n < 6) return;
      // Only the directions the geometry constrains move (solution
      // remapping). Rotations are measured as the arc at the surfels'
      // typical range L, so that eigenvalues of rotation and translation
      // compare in one unit (else every translation looks degenerate next
      // to a rotation levered by tens of metres).
      const double L = std::sqrt(std::max(N.H.topLeftCorner<3, 3>().trace(), 1e-12) /
                                 std::max(N.H.bottomRightCorner<3, 3>().trace(), 1e-12));
      Vec6d scale;
      scale << Eigen::Vector3d::Constant(1.0 / std::max(L, 1e-3)), Eigen::Vector3d::Ones();
      const Mat6d Hs = scale.asDiagonal() * N.H * scale.asDiagonal();
      const Vec6d gs = scale.asDiagonal() * N.g;
      Eigen::SelfAdjointEigenSolver<Mat6d> es(Hs);
      const Vec6d ev = es.eigenvalues();
      if (!(ev(5) > 0.0)) return;
      Vec6d delta = Vec6d::Zero();
      for (int i = 0; i < 6; ++i) {
        if (ev(i) < kRemapRatio * cfg.degeneracy_ratio * ev(5)) continue;
        const Vec6d v = es.eigenvectors().col(i);
        delta -= v * (v.dot(gs) / ev(i));
      }
      delta = scale.asDiagonal() * delta;
      const Eigen::Matrix3d dR = so3_exp<double>(Eigen::Vector3d(delta.head<3>())).toRotationMatrix();
      R = dR * R;
      t = dR * t + delta.tail<3>();
      const double step_t = delta.tail<3>().norm(), step_r = delta.head<3>().norm();
      // Converged on this level: the step is far below the level's resolution.
      if (step_t < 0.01 * cell && step_r < 0.001 * cell / grid.coarsest_cell) return;
    }
  };
  if (!every_level) {
    // In flight the prediction is nearly always good, and a coarse level's
    // own answer is biased by a good part of its cell (its cells cut a sweep
    // and the map differently: on indoor_gate the coarsest "corrects" a
    // millimetre-good prediction by 4 cm at the median, 0.33 m at the 99th
    // percentile). Quick looks (three steps, every k-th surfel, matched
    // within one cell) keep the prediction when they find it within their
    // level's bias; otherwise the full alignment runs and the fit decides.
    auto suspect = [&](int look, double shift, double turn) {
      size_t n = 0;
      for (const ScanSurfel& sf : scan.surfels) n += sf.level == look ? 1 : 0;
      const std::vector<std::vector<Placed>> some = place(look, std::max<size_t>(1, n / kQuickSurfels));
      R.setIdentity();
      t.setZero();
      align_level(look, grid.cell_size(look), std::min(cfg.basin_steps, kQuickSteps), some[static_cast<size_t>(look)]);
      return t.norm() >= shift || Eigen::AngleAxisd(R).angle() >= turn;
    };
    // The second level (half the bias) sees errors of a decimetre or a
    // degree within its 0.5 m reach; the coarsest (1 m reach) those beyond.
    // A sparse sweep may have next to no second-level surfels: the coarsest
    // then looks for both.
    size_t second_count = 0;
    for (const ScanSurfel& sf : scan.surfels) second_count += sf.level == 1 ? 1 : 0;
    const int second = grid.levels > 1 && second_count >= kQuickSurfels / 4 ? 1 : 0;
    if (!suspect(second, kSuspectShift * grid.cell_size(0), kSuspectTurn) &&
        (second == 0 || !suspect(0, kSuspectFarShift * grid.cell_size(0), kSuspectFarTurn)))
      return out;
    R.setIdentity();
    t.setZero();
  }
  out.full = true;
  const std::vector<std::vector<Placed>> by_level = place(-1, 1);
  for (int level = 0; level < grid.levels; ++level)
    align_level(level, level == 0 ? std::max(cfg.basin_radius, grid.cell_size(0)) : grid.cell_size(level),
                cfg.basin_steps, by_level[static_cast<size_t>(level)]);
  out.moved = t.norm();
  out.turned = Eigen::AngleAxisd(R).angle();
  // ... and then only an alignment that fits the sweep better than the
  // prediction does replaces it: the robust weights summed over every level
  // (a sparse sweep may have no fine surfels at all).
  if (!every_level) {
    // The finer levels brought it back to (about) the prediction: the
    // coarsest level's answer was its bias, and the rounds take it from here.
    const double finest = grid.cell_size(grid.levels - 1);
    if (t.norm() < 0.25 * finest && Eigen::AngleAxisd(R).angle() < 0.25 * finest / 10.0) {
      out.moved = out.turned = 0.0;
      return out;
    }
    double fit_corrected = 0.0, fit_predicted = 0.0;
    for (int level = 0; level < grid.levels; ++level) {
      const std::vector<Placed>& surfels = by_level[static_cast<size_t>(level)];
      const double cell = grid.cell_size(level);
      // Unwidened: how many surfels fit within their own few-centimetre spread.
      fit_corrected += linearise(surfels, map, level, cell, 0.0, R, t, pivot, cfg, pool).weight;
      fit_predicted += linearise(surfels, map, level, cell, 0.0, Eigen::Matrix3d::Identity(),
                                 Eigen::Vector3d::Zero(), pivot, cfg, pool)
                           .weight;
    }
    if (!(fit_corrected > kBetterFit * fit_predicted)) {
      out.moved = out.turned = 0.0;
      return out;
    }
  }
  out.correction = Iso3::Identity();
  out.correction.linear() = R;
  out.correction.translation() = pivot + t - R * pivot;
  return out;
}

void apply_correction(UniformSpline* spline, long first_free, const Iso3& correction) {
  const Eigen::Quaterniond dq(correction.rotation());
  for (long j = std::max(first_free, spline->first_index()); j < spline->end_index(); ++j) {
    ControlPoint& c = spline->at(j);
    c.q = (dq * c.q).normalized();
    c.p = correction * c.p;
  }
}

}  // namespace kestrel::mars
