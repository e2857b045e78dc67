#include "scan_matcher.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/search/kdtree.h>
#if __has_include(<nanoflann.hpp>)
#include <nanoflann.hpp>
#define KESTREL_GICP_NANOFLANN 1
#endif

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace kestrel::gicp {

namespace {

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using PclGicp = pcl::GeneralizedIterativeClosestPoint<Point, Point>;

Cloud::Ptr to_cloud(const std::vector<Vec3f>& points) {
  Cloud::Ptr c(new Cloud);
  c->reserve(points.size());
  for (const Vec3f& p : points) c->push_back(Point(p.x(), p.y(), p.z()));
  return c;
}

Cloud::Ptr voxel(const Cloud::Ptr& in, double leaf) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<Point> vg;
  vg.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
  vg.setInputCloud(in);
  vg.filter(*out);
  return out;
}

// What PCL 1.13's GICP reports (pcl/registration/impl/gicp.hpp,
// computeTransformation): its loop ends with
//     if (nr_iterations_ >= max_iterations_ || delta < 1) { converged_ = true; ...
// so hasConverged() is true whenever the iterations ran out, however far the
// last step still moved. It is false only if the BFGS step threw (too few
// correspondences, a failed solve) or a source point found no neighbour.
// GICP overrides ICP's computeTransformation and never updates ICP's
// DefaultConvergenceCriteria, so getConvergeCriteria()->getConvergenceState()
// stays CONVERGENCE_CRITERIA_NOT_CONVERGED whatever happens (and ICP's own
// criteria count the iteration limit as converged too, unless
// setFailureAfterMaxIterations). `delta` is the largest change of a
// translation entry / transformation_epsilon_ or of a rotation-matrix entry
// / rotation_epsilon_ in the last iteration, and it is not exposed: this
// subclass wraps the per-iteration solver to record the same step.
class ObservedGicp : public PclGicp {
 public:
  ObservedGicp() {
    const auto solve = rigid_transformation_estimation_;
    rigid_transformation_estimation_ = [this, solve](const Cloud& src, const pcl::Indices& src_idx, const Cloud& tgt,
                                                      const pcl::Indices& tgt_idx, Matrix4& T) {
      const Matrix4 before = T;  // PCL passes its transformation_, updated in place
      solve(src, src_idx, tgt, tgt_idx, T);
      last_translation_ = (T.topRightCorner<3, 1>() - before.topRightCorner<3, 1>()).cwiseAbs().maxCoeff();
      last_rotation_ = (T.topLeftCorner<3, 3>() - before.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff();
      ++steps_;
    };
  }
  ObservedGicp(const ObservedGicp&) = delete;  // the wrapper holds `this`
  ObservedGicp& operator=(const ObservedGicp&) = delete;

  int steps() const { return steps_; }
  double last_translation_step() const { return last_translation_; }
  double last_rotation_step() const { return last_rotation_; }
  /// Computed at the first align() after setInputTarget, then reused.
  const MatricesVectorPtr& target_covariances() const { return target_covariances_; }
  /// Of the last source, in its own frame, computed by align().
  const MatricesVectorPtr& source_covariances() const { return input_covariances_; }
  /// The variance GICP gives a point along its plane's normal (1 in the plane).
  double plane_epsilon() const { return gicp_epsilon_; }

 protected:
  void computeTransformation(PointCloudSource& output, const Matrix4& guess) override {
    steps_ = 0;
    last_translation_ = last_rotation_ = std::numeric_limits<double>::infinity();
    PclGicp::computeTransformation(output, guess);
  }

 private:
  int steps_ = 0;
  double last_translation_ = 0, last_rotation_ = 0;
};

#ifdef KESTREL_GICP_NANOFLANN
// PCL's KdTreeFLANN answers each single-point query through FLANN's batch
// knnSearch, which opens an OpenMP parallel region per call (num_threads 1,
// but libgomp still sets up a team and ends it with a futex syscall): on
// this machine about half of a pair registration's time went to libgomp and
// the kernel, not to the search. The same exact nearest neighbours from
// nanoflann, behind PCL's interface, without that. (Used by the pair
// registration only; the sequence keeps PCL's own tree.)
class NanoKdTree : public pcl::search::KdTree<Point> {
 public:
  NanoKdTree() : pcl::search::KdTree<Point>(true) {}

  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    if (indices) {  // not how GICP uses it: PCL's own tree then
      index_.reset();
      pcl::search::KdTree<Point>::setInputCloud(cloud, indices);
      return;
    }
    input_ = cloud;
    indices_.reset();
    adaptor_.cloud = cloud.get();
    index_ = std::make_unique<Index>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }

  int nearestKSearch(const Point& p, int k, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances) const override {
    if (!index_) return pcl::search::KdTree<Point>::nearestKSearch(p, k, k_indices, k_sqr_distances);
    const size_t want = std::min(static_cast<size_t>(std::max(k, 0)), input_->size());
    ids_.resize(want);
    k_sqr_distances.resize(want);
    nanoflann::KNNResultSet<float, uint32_t> result(want);
    result.init(ids_.data(), k_sqr_distances.data());
    const float q[3] = {p.x, p.y, p.z};
    index_->findNeighbors(result, q, nanoflann::SearchParams());
    const size_t n = result.size();
    k_indices.resize(n);
    k_sqr_distances.resize(n);
    for (size_t i = 0; i < n; ++i) k_indices[i] = static_cast<pcl::index_t>(ids_[i]);
    return static_cast<int>(n);
  }

  int radiusSearch(const Point& p, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override {
    if (!index_) return pcl::search::KdTree<Point>::radiusSearch(p, radius, k_indices, k_sqr_distances, max_nn);
    std::vector<std::pair<uint32_t, float>> found;
    const float q[3] = {p.x, p.y, p.z};
    index_->radiusSearch(q, static_cast<float>(radius * radius), found, nanoflann::SearchParams(32, 0, true));
    if (max_nn > 0 && found.size() > max_nn) found.resize(max_nn);
    k_indices.resize(found.size());
    k_sqr_distances.resize(found.size());
    for (size_t i = 0; i < found.size(); ++i) {
      k_indices[i] = static_cast<pcl::index_t>(found[i].first);
      k_sqr_distances[i] = found[i].second;
    }
    return static_cast<int>(found.size());
  }

 private:
  struct Adaptor {
    const Cloud* cloud = nullptr;
    size_t kdtree_get_point_count() const { return cloud->size(); }
    float kdtree_get_pt(size_t i, size_t dim) const { return (*cloud)[i].data[dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box& /*box*/) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, uint32_t>;
  Adaptor adaptor_;
  std::unique_ptr<Index> index_;
  mutable std::vector<uint32_t> ids_;
};
#endif

std::string format(const char* fmt, double a, double b, double c = 0, double d = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

}  // namespace

std::vector<Vec3f> voxel_filter(const std::vector<Vec3f>& points, double leaf) {
  const Cloud::Ptr c = voxel(to_cloud(points), leaf);
  std::vector<Vec3f> out;
  out.reserve(c->size());
  for (const Point& p : *c) out.emplace_back(p.x, p.y, p.z);
  return out;
}

struct ScanMatcher::Impl {
  GicpConfig cfg;
  ObservedGicp gicp;
  Cloud::Ptr target;
  Cloud::Ptr source;        ///< voxel filtered, by set_source()
  bool source_set = false;  ///< given to GICP since set_source()

  /// The fitness of `source` at T, once GICP aligned it: that built the
  /// target's kd-tree and both clouds' covariances.
  Fitness fitness_at(const Cloud& source, const Iso3& T) const;
};

ScanMatcher::ScanMatcher(const GicpConfig& cfg, bool fast_search) : impl_(new Impl) {
  cfg.validate();
  impl_->cfg = cfg;
#ifdef KESTREL_GICP_NANOFLANN
  if (fast_search) {
    impl_->gicp.setSearchMethodTarget(pcl::search::KdTree<Point>::Ptr(new NanoKdTree));
    impl_->gicp.setSearchMethodSource(pcl::search::KdTree<Point>::Ptr(new NanoKdTree));
  }
#else
  (void)fast_search;
#endif
  impl_->gicp.setMaxCorrespondenceDistance(cfg.max_correspondence);
  impl_->gicp.setMaximumIterations(cfg.max_iterations);
  impl_->gicp.setCorrespondenceRandomness(cfg.k_correspondences);
  impl_->gicp.setTransformationEpsilon(cfg.transformation_epsilon);
  impl_->gicp.setRotationEpsilon(cfg.rotation_epsilon);
}

ScanMatcher::~ScanMatcher() = default;

void ScanMatcher::set_target(const std::vector<Vec3f>& points) {
  impl_->target = voxel(to_cloud(points), impl_->cfg.map_voxel);
  impl_->gicp.setInputTarget(impl_->target);  // drops the old target's covariances
}

bool ScanMatcher::has_target() const { return impl_->target != nullptr; }

MatchResult ScanMatcher::align(const std::vector<Vec3f>& source_points, const Iso3& guess) {
  set_source(source_points);
  return align(guess);
}

void ScanMatcher::set_source(const std::vector<Vec3f>& source_points) {
  Impl& m = *impl_;
  m.source = voxel(to_cloud(source_points), m.cfg.scan_voxel);
  m.source_set = false;
}

MatchResult ScanMatcher::align(const Iso3& guess) {
  Impl& m = *impl_;
  MatchResult r;
  r.T = guess;
  if (!m.source) throw std::logic_error("ScanMatcher::align: no source");
  const Cloud::Ptr source = m.source;
  const size_t k = static_cast<size_t>(m.cfg.k_correspondences);
  // PCL's computeCovariances returns without covariances for a cloud of
  // fewer than k points, and GICP then reads past the end of them.
  if (!m.target || m.target->size() < k || source->size() < k) {
    r.failure = "too few points for GICP (source " + std::to_string(source->size()) + ", target " +
                std::to_string(m.target ? m.target->size() : 0) + ", need " + std::to_string(k) + " each)";
    r.fitness.points = source->size();
    return r;
  }
  if (!m.source_set) {  // else GICP keeps the source's kd-tree and covariances
    m.gicp.setInputSource(source);
    m.source_set = true;
  }
  Cloud aligned;
  m.gicp.align(aligned, guess.matrix().cast<float>());
  r.iterations = m.gicp.steps();
  r.last_translation_step = m.gicp.last_translation_step();
  r.last_rotation_step = m.gicp.last_rotation_step();
  // The step rule is PCL's own `delta < 1`; hasConverged() adds that GICP
  // did not give up. A small step is all PCL's loop knows: it stops when
  // BFGS, restarted from its last result, no longer moves, which leaves
  // GICP's own Gauss-Newton step at the result at 1-20 mm on real scans
  // (the accuracy PCL's GICP has), and rarely (2 of 48 real pairs) BFGS
  // stalls in the first iteration 4-5 cm short. No step rule tells that
  // stall from convergence; the fitness gates do not see 5 cm either.
  r.converged = m.gicp.hasConverged() && r.iterations > 0 && r.last_translation_step < m.cfg.transformation_epsilon &&
                r.last_rotation_step < m.cfg.rotation_epsilon;
  if (m.gicp.hasConverged()) {
    r.T.matrix() = m.gicp.getFinalTransformation().cast<double>();
    r.T.linear() = Eigen::Quaterniond(r.T.rotation()).normalized().toRotationMatrix();
  }
  r.fitness = m.fitness_at(*source, r.T);

  std::vector<std::string> why;
  if (!m.gicp.hasConverged()) {
    why.push_back("GICP gave up after " + std::to_string(r.iterations) +
                  " iterations (too few correspondences or a failed BFGS solve)");
  } else if (!r.converged) {
    why.push_back(format("GICP stopped at max_iterations with the last step %.2g m, %.2g (epsilons %.2g m, %.2g)",
                         r.last_translation_step, r.last_rotation_step, m.cfg.transformation_epsilon,
                         m.cfg.rotation_epsilon));
  }
  if (r.fitness.inlier_ratio < m.cfg.min_inlier_ratio)
    why.push_back(format("only %.0f%% of the source within max_correspondence of the target (min_inlier_ratio %.0f%%)",
                         100 * r.fitness.inlier_ratio, 100 * m.cfg.min_inlier_ratio));
  if (r.fitness.rms > m.cfg.max_inlier_rms)
    why.push_back(format("inlier point-to-plane RMS %.3f m above max_inlier_rms %.3f m", r.fitness.rms,
                         m.cfg.max_inlier_rms));
  for (const std::string& w : why) r.failure += (r.failure.empty() ? "" : ", ") + w;
  return r;
}

Fitness ScanMatcher::Impl::fitness_at(const Cloud& source, const Iso3& T) const {
  Fitness f;
  f.points = source.size();
  const auto& target_cov = gicp.target_covariances();
  const auto& source_cov = gicp.source_covariances();
  if (!target_cov || target_cov->size() != target->size() || !source_cov || source_cov->size() != source.size())
    return f;  // GICP returned before computing them
  const auto tree = gicp.getSearchMethodTarget();  // built on the target by align()
  const Mat3 R = T.rotation();
  const Eigen::Matrix3f Rf = R.cast<float>();
  const Eigen::Vector3f tf = T.translation().cast<float>();
  const double gate = cfg.max_correspondence * cfg.max_correspondence;
  // GICP's covariances are its plane model, U diag(1, 1, eps) U^T: the
  // smallest eigenvector is the normal. Its metric for a correspondence is
  // (R C_source R^T + C_target)^-1, whose strongest direction is 1 / (2 eps)
  // where both planes agree and which fades as their normals part (a far
  // floor's sparse rings, an edge). Scaled by 2 eps, a residual along an
  // agreed normal has 1 sigma = point_noise, and the information is the
  // Gauss-Newton Hessian of the objective GICP minimised.
  const double weight = 2.0 * gicp.plane_epsilon() / (cfg.point_noise * cfg.point_noise);
  pcl::Indices nn(1);
  std::vector<float> d2(1);
  double sum_sq = 0;
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3f rotated = Rf * source[i].getVector3fMap();
    Point q;
    q.getVector3fMap() = rotated + tf;
    if (tree->nearestKSearch(q, 1, nn, d2) < 1 || d2[0] >= gate) continue;
    const size_t j = static_cast<size_t>(nn[0]);
    const Mat3& Ct = (*target_cov)[j];
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(Ct);
    const Vec3 n = es.eigenvectors().col(0);
    const double residual = n.dot((q.getVector3fMap() - (*target)[j].getVector3fMap()).cast<double>());
    sum_sq += residual * residual;
    ++f.inliers;
    // d (R p + t) / d [position, rotation about the source origin] = [I, -(R p)^].
    const Vec3 rp = rotated.cast<double>();
    Eigen::Matrix<double, 3, 6> J;
    J << 1, 0, 0, 0, rp.z(), -rp.y(),  //
        0, 1, 0, -rp.z(), 0, rp.x(),   //
        0, 0, 1, rp.y(), -rp.x(), 0;
    const Mat3 W = (R * (*source_cov)[i] * R.transpose() + Ct).inverse();
    f.information.noalias() += weight * J.transpose() * W * J;
  }
  f.inlier_ratio = f.points ? static_cast<double>(f.inliers) / static_cast<double>(f.points) : 0.0;
  f.rms = f.inliers ? std::sqrt(sum_sq / static_cast<double>(f.inliers)) : 0.0;
  return f;
}

}  // namespace kestrel::gicp
