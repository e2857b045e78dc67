#include "registration.hpp"

#include <Eigen/Eigenvalues>

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include "spline_costs.hpp"

namespace kestrel::mars {

void index_segments(WindowScan* w, int segments) {
  w->segment_begin.assign(static_cast<size_t>(segments) + 1, 0);
  w->segment_time.assign(static_cast<size_t>(segments), 0.0);
  std::vector<double> tsum(static_cast<size_t>(segments), 0.0);
  w->placed.clear();
  w->placed.reserve(w->surfels.size());
  for (const ScanSurfel& s : w->surfels) {
    ++w->segment_begin[static_cast<size_t>(s.segment) + 1];
    tsum[static_cast<size_t>(s.segment)] += s.time;
    w->placed.push_back({s.mean, s.time, s.level});
  }
  for (int s = 0; s < segments; ++s) {
    const int n = w->segment_begin[s + 1];
    w->segment_time[s] = w->stamp + (n > 0 ? tsum[s] / n : (s + 0.5) * w->period / segments);
    w->segment_begin[s + 1] += w->segment_begin[s];
  }
}

Eigen::Matrix3d pair_information(const Eigen::Matrix3d& sigma, double extent_weight, Eigen::Vector3d* line_cross) {
  if (line_cross) line_cross->setZero();
  if (extent_weight >= 1.0) return sigma.inverse();
  constexpr double kExtended = 3.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(sigma);
  const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(1e-12);  // ascending
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) w[i] = (lambda[i] >= kExtended * lambda[0] ? extent_weight : 1.0) / lambda[i];
  const bool line = lambda[2] >= kExtended * lambda[0] && lambda[1] < kExtended * lambda[0];
  if (line && line_cross) *line_cross = es.eigenvectors().col(1) * std::sqrt((1.0 - extent_weight) * w[1]);
  return es.eigenvectors() * w.asDiagonal() * es.eigenvectors().transpose();
}

namespace {

double robust_weight(const MarsConfig& cfg, double d2) {
  const double c = cfg.loss_scale;
  switch (cfg.loss) {
    case RobustLoss::Cauchy: return (c * c) / (c * c + d2);  // 1 / (1 + d2 / c^2), one division
    case RobustLoss::Huber: {
      const double d = std::sqrt(d2);
      return d <= c ? 1.0 : c / d;
    }
    case RobustLoss::None: break;
  }
  return 1.0;
}

/// The surfel residuals of one intra-scan segment, linearised around the
/// segment's pose x = [phi, p] (phi: left rotation increment).
struct SegmentLinearisation {
  long index = 0;
  double u = 0.0;
  SplineSample<double> at;
  Mat6d H = Mat6d::Zero();
  Vec6d g = Vec6d::Zero();
  int residuals = 0;
  double cost = 0.0;
};

/// Associates one surfel at the current spline; false if it has no partner.
struct Association {
  Eigen::Vector3d q, e;
  Eigen::Matrix3d omega;
  double w, d2;
};

}  // namespace

Eigen::Matrix3d without_weak_share(const Eigen::Matrix3d& omega, const WeakAxes& weak, const Eigen::Vector3d& line_cross) {
  Eigen::Matrix3d out = omega - line_cross * line_cross.transpose();
  for (const Eigen::Vector3d& d : weak.axes) {
    if (!(d.dot(out * d) < kStrongShare * out.trace())) continue;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    out = P * out * P;
  }
  return out;
}

namespace {

bool associate(WindowScan* w, size_t k, const Eigen::Matrix3d& R0, const SplineSample<double>& at, double dt_seg,
               const LocalSurfelMap& map, const MarsConfig& cfg, const WeakAxes& weak, Association* out,
               Eigen::Vector3d* a0) {
  const WindowScan::Placed& s = w->placed[k];
  *a0 = R0 * s.mean;
  // First-order motion inside the segment: the surfel sits dt_seg from the segment time.
  out->q = *a0 + dt_seg * at.omega.cross(*a0) + at.p + dt_seg * at.v;
  const double recheck = 0.2 * cfg.grid.cell_size(s.level);
  WindowScan::Partner& c = w->assoc[k];
  if (c.id == -2 || (out->q - c.at.cast<double>()).squaredNorm() > recheck * recheck) {
    c.id = map.nearest_id(s.level, out->q);
    c.at = out->q.cast<float>();
    if (c.id >= 0) {
      const LocalSurfelMap::Match& m = map.match(c.id);
      c.mean = m.mean;
      // Rounds turn the surfel by mrad: its combined covariance is kept until it is re-associated.
      const double floor2 = cfg.surfel_noise_floor * cfg.surfel_noise_floor;
      const Eigen::Matrix3d& scan_cov = w->surfels[k].match_cov;  // only when re-associated
      const Eigen::Matrix3d sigma =
          m.match_cov + R0 * scan_cov * R0.transpose() + Eigen::Matrix3d::Identity() * (2.0 * floor2);
      Eigen::Vector3d cross;
      c.omega = pair_information(sigma, cfg.extent_weight, &cross);
      c.line_cross = cross.cast<float>();
    }
  }
  if (c.id < 0) return false;
  out->omega = weak.axes.empty() ? c.omega : without_weak_share(c.omega, weak, c.line_cross.cast<double>());
  out->e = out->q - c.mean;
  out->d2 = out->e.dot(out->omega * out->e);
  out->w = robust_weight(cfg, out->d2);
  return true;
}

/// Invalidates a scan's association cache when the map changed.
void prepare_cache(WindowScan* w, const LocalSurfelMap& map) {
  if (w->assoc_version == map.version() && w->assoc.size() == w->surfels.size()) return;
  WindowScan::Partner never;
  never.at = Eigen::Vector3f::Zero();
  w->assoc.assign(w->surfels.size(), never);
  w->assoc_version = map.version();
}

SegmentLinearisation linearise_segment(const UniformSpline& spline, WindowScan* w, int seg,
                                       const LocalSurfelMap& map, const MarsConfig& cfg, const WeakAxes& weak) {
  SegmentLinearisation L;
  const double tau = w->segment_time[seg];
  L.index = spline.locate(tau, &L.u);
  L.at = spline.sample(tau);
  const Eigen::Matrix3d R0 = L.at.q.toRotationMatrix();
  // H = sum D^T W D, g = sum D^T W e with D = [-hat(a0), I] and W = w Omega
  // (symmetric), by 3x3 blocks: with B = hat(a0) W (= D_rot^T W),
  // H_rr = -B hat(a0), H_rp = B, H_pp = W, g_r = B e, g_p = W e.
  Eigen::Matrix3d Hrr = Eigen::Matrix3d::Zero(), Hrp = Eigen::Matrix3d::Zero(), Hpp = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gr = Eigen::Vector3d::Zero(), gp = Eigen::Vector3d::Zero();
  for (int k = w->segment_begin[seg]; k < w->segment_begin[seg + 1]; ++k) {
    const double dts = w->stamp + w->placed[static_cast<size_t>(k)].time - tau;
    Association a;
    Eigen::Vector3d a0;
    if (!associate(w, static_cast<size_t>(k), R0, L.at, dts, map, cfg, weak, &a, &a0)) continue;
    const Eigen::Matrix3d W = a.w * a.omega;
    const Eigen::Matrix3d ha = hat<double>(a0);
    const Eigen::Matrix3d B = ha.lazyProduct(W);
    const Eigen::Vector3d We = W * a.e;
    Hrr.noalias() -= B.lazyProduct(ha);
    Hrp += B;
    Hpp += W;
    gr.noalias() += ha * We;  // = B e
    gp += We;
    L.cost += a.w * a.d2;
    ++L.residuals;
  }
  L.H << Hrr, Hrp, Hrp.transpose(), Hpp;
  L.g << gr, gp;
  return L;
}

/// Motion prior: the spline's second difference of consecutive control points.
struct SmoothnessCost {
  double inv_sp, inv_sr;
  template <typename T>
  bool operator()(const T* q0, const T* p0, const T* q1, const T* p1, const T* q2, const T* p2, T* res) const {
    const Eigen::Map<const QuatT<T>> Q0(q0), Q1(q1), Q2(q2);
    const Eigen::Map<const Vec3T<T>> P0(p0), P1(p1), P2(p2);
    Eigen::Map<Vec3T<T>> rp(res), rr(res + 3);
    rp = ((P2 - P1) - (P1 - P0)) * T(inv_sp);
    rr = (so3_log<T>(QuatT<T>(Q1.conjugate() * Q2)) - so3_log<T>(QuatT<T>(Q0.conjugate() * Q1))) * T(inv_sr);
    return true;
  }
};

}  // namespace

/// Fills result->localizability from the associations' translation
/// information terms (RegistrationResult::localizability).
static void localizability(const std::vector<Eigen::Matrix3d>& terms, RegistrationResult* result) {
  const Mat6& H = result->information;
  const Mat3 Hrr = H.block<3, 3>(3, 3) + Mat3::Identity() * 1e-9;
  const Mat3 marginal = H.block<3, 3>(0, 0) - H.block<3, 3>(0, 3) * Hrr.ldlt().solve(H.block<3, 3>(3, 0));
  Eigen::SelfAdjointEigenSolver<Mat3> es(marginal);
  result->localizability_directions = es.eigenvectors();
  result->localizability.setZero();
  for (const Eigen::Matrix3d& A : terms) {
    const double tr = A.trace();
    if (!(tr > 0)) continue;
    for (int i = 0; i < 3; ++i) {
      const Vec3 v = es.eigenvectors().col(i);
      const double c = v.dot(A * v);
      if (c >= kStrongShare * tr) result->localizability[i] += c;
    }
  }
}

RegistrationResult register_window(UniformSpline* spline, const std::vector<WindowScan*>& window,
                                   const LocalSurfelMap& map, const MarsConfig& cfg, long first_free,
                                   WorkerPool* pool, const WeakAxes& weak, const AxisPrior& prior) {
  RegistrationResult result;
  if (window.empty()) return result;
  WindowScan& newest = *window.back();
  const double t_end = newest.stamp + newest.period;
  for (WindowScan* w : window) {
    if (w->placed.size() != w->surfels.size())
      throw std::logic_error("register_window: a window scan's surfels were not indexed (index_segments)");
    prepare_cache(w, map);
  }
  // The (scan, segment) pairs with surfels, in window order: each is
  // linearised on its own (it writes only its surfels' association cache).
  std::vector<std::pair<WindowScan*, int>> items;
  for (WindowScan* w : window) {
    const int segments = static_cast<int>(w->segment_time.size());
    for (int seg = 0; seg < segments; ++seg)
      if (w->segment_begin[seg + 1] != w->segment_begin[seg]) items.emplace_back(w, seg);
  }
  std::vector<SegmentLinearisation> lin(items.size());

  for (int round = 0; round < cfg.iterations; ++round) {
    const SplineSample<double> before = spline->sample(t_end);
    ceres::Problem::Options popt;
    popt.manifold_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(popt);
    auto add_blocks = [&](long i0, int n) {
      for (long j = i0; j < i0 + n; ++j) {
        ControlPoint& c = spline->at(j);
        if (!problem.HasParameterBlock(c.q.coeffs().data())) {
          problem.AddParameterBlock(c.q.coeffs().data(), 4, new ceres::EigenQuaternionManifold());
          problem.AddParameterBlock(c.p.data(), 3);
          if (j < first_free) {
            problem.SetParameterBlockConstant(c.q.coeffs().data());
            problem.SetParameterBlockConstant(c.p.data());
          }
        }
      }
    };
    // The 4 control points (rotation, position interleaved) of segment i, in the problem.
    auto segment_blocks = [&](long i, double* b[8]) {
      add_blocks(i, 4);
      for (int k = 0; k < 4; ++k) {
        b[2 * k] = spline->at(i + k).q.coeffs().data();
        b[2 * k + 1] = spline->at(i + k).p.data();
      }
    };
    const UniformSpline& current = *spline;
    parallel_for(pool, static_cast<int>(items.size()), [&](int i, int) {
      lin[static_cast<size_t>(i)] = linearise_segment(current, items[static_cast<size_t>(i)].first,
                                                      items[static_cast<size_t>(i)].second, map, cfg, weak);
    });
    int residual_blocks = 0;
    for (const SegmentLinearisation& L : lin) {
      if (L.residuals == 0 || L.index + 3 < first_free) continue;
      Mat6d H = L.H;
      H.diagonal().array() += 1e-6 * H.trace() / 6.0 + 1e-9;
      Eigen::LLT<Mat6d> llt(H);
      if (llt.info() != Eigen::Success) continue;
      auto* cost =
          new SegmentCost(SegmentResidual{L.u, spline->dt(), llt.matrixU(), llt.matrixL().solve(L.g), L.at});
      double* b[8];
      segment_blocks(L.index, b);
      problem.AddResidualBlock(cost, nullptr, b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]);
      ++residual_blocks;
    }
    if (residual_blocks == 0) break;
    if (cfg.imu_tilt_std > 0.0) {
      for (WindowScan* w : window) {
        for (const TiltObservation& o : w->tilt) {
          double u;
          const long i = spline->locate(o.time, &u);
          if (i + 3 < first_free) continue;  // the prior would only act on fixed control points
          auto* cost =
              new TiltPriorAnalyticCost(TiltPriorCost{u, spline->dt(), o.weight * o.inv_std, o.up_lidar});
          double* b[8];
          segment_blocks(i, b);
          problem.AddResidualBlock(cost, nullptr, b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]);
        }
      }
    }
    if (prior.active()) {
      double u;
      const long i = spline->locate(prior.time, &u);
      if (i + 3 >= first_free) {
        AxisPriorCost c{u, spline->dt(), prior.inv_std, Eigen::Matrix3d::Zero(), prior.position};
        for (size_t k = 0; k < prior.axes.size() && k < 3; ++k) c.rows.row(static_cast<Eigen::Index>(k)) = prior.axes[k].transpose();
        double* b[8];
        segment_blocks(i, b);
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AxisPriorCost, 3, 4, 3, 4, 3, 4, 3, 4, 3>(new AxisPriorCost(c)),
                                 nullptr, b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]);
        result.axis_prior_applied = true;
      }
    }
    for (long j = std::max(first_free, spline->first_index() + 2); j < spline->end_index(); ++j) {
      if (!problem.HasParameterBlock(spline->at(j).q.coeffs().data())) continue;
      add_blocks(j - 2, 3);
      auto* cost = new SmoothnessCost{1.0 / cfg.smoothness_position, 1.0 / cfg.smoothness_rotation};
      // Huber on the squared norm in sigmas: quadratic up to smoothness_loss sigmas, then linear.
      ceres::LossFunction* loss =
          cfg.smoothness_loss > 0.0 ? new ceres::HuberLoss(cfg.smoothness_loss) : nullptr;
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SmoothnessCost, 6, 4, 3, 4, 3, 4, 3>(cost), loss,
                               spline->at(j - 2).q.coeffs().data(), spline->at(j - 2).p.data(),
                               spline->at(j - 1).q.coeffs().data(), spline->at(j - 1).p.data(),
                               spline->at(j).q.coeffs().data(), spline->at(j).p.data());
    }
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = cfg.solver_iterations;
    opt.num_threads = cfg.threads;
    opt.logging_type = ceres::SILENT;
    opt.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(opt, &problem, &summary);
    result.final_cost = summary.final_cost;
    ++result.rounds;
    const SplineSample<double> after = spline->sample(t_end);
    const double dp = (after.p - before.p).norm();
    const double dr = so3_log<double>(after.q * before.q.conjugate()).norm();
    if (dp < cfg.convergence_position && dr < cfg.convergence_rotation) break;
  }

  // Information of the newest scan's end pose (left perturbation about the
  // sensor): the Hessian of its surfel residuals, for covariance and degeneracy.
  const SplineSample<double> end = spline->sample(t_end);
  const int segments = static_cast<int>(newest.segment_time.size());
  struct Found {
    bool ok = false;
    Association a;
  };
  std::vector<Found> found(newest.surfels.size());
  parallel_for(pool, segments, [&](int seg, int) {  // associations in parallel ...
    const double tau = newest.segment_time[seg];
    const SplineSample<double> at = spline->sample(tau);
    const Eigen::Matrix3d R0 = at.q.toRotationMatrix();
    for (int k = newest.segment_begin[seg]; k < newest.segment_begin[seg + 1]; ++k) {
      Eigen::Vector3d a0;
      Found& f = found[static_cast<size_t>(k)];
      f.ok = associate(&newest, static_cast<size_t>(k), R0, at, newest.stamp + newest.placed[static_cast<size_t>(k)].time - tau,
                       map, cfg, weak, &f.a, &a0);
    }
  });
  // Each point is summed into a surfel on every level that reaches it, so
  // summing every level's residuals counts it several times over and the
  // covariance comes out several times too confident. As in the MARS
  // authors' adaptive level selection, the information takes each place
  // from its finest level only: a coarser surfel counts only outside the
  // region of the next finer level (every level's region is centred on the
  // sensor, as the scan's grid is).
  const GridSpec& grid = cfg.grid;
  auto covered_by_finer = [&](const WindowScan::Placed& s) {
    if (s.level + 1 >= grid.levels) return false;
    const double half = 0.5 * grid.side(s.level + 1);
    return s.mean.cwiseAbs().maxCoeff() < half;
  };
  std::vector<Eigen::Matrix3d> translation_terms;
  translation_terms.reserve(found.size());
  Vec6d gradient = Vec6d::Zero();
  for (size_t k = 0; k < found.size(); ++k) {  // ... summed in surfel order
    const Found& f = found[k];
    ++result.newest_surfels;
    if (!f.ok) continue;
    ++result.associations;
    if (covered_by_finer(newest.placed[k])) continue;
    Eigen::Matrix<double, 3, 6> D;
    D.block<3, 3>(0, 0).setIdentity();
    D.block<3, 3>(0, 3) = -hat<double>(Eigen::Vector3d(f.a.q - end.p));
    result.information.noalias() += D.transpose() * (f.a.w * f.a.omega) * D;
    gradient.noalias() += D.transpose() * (f.a.w * f.a.omega * f.a.e);
    translation_terms.push_back(f.a.w * f.a.omega);
  }
  localizability(translation_terms, &result);
  {
    // Regularised as the rounds' blocks are: a direction with no information takes no step.
    Mat6 H = result.information;
    H.diagonal().array() += 1e-6 * H.trace() / 6.0 + 1e-9;
    result.scan_step = -H.ldlt().solve(gradient);
  }
  // Nor are the residuals independent: a surfel's mean is off by where in
  // its cell the points fell, much the same way for its neighbours on one
  // structure. Measured over independent simulated pairs (NEES, test_pair_
  // registration), the information overstates what a sweep knows by about
  // cfg.residual_correlation.
  result.information /= cfg.residual_correlation;
  return result;
}

}  // namespace kestrel::mars
