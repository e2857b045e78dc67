#include "trajectory_metrics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kestrel::odom {

std::vector<PosePair> associate(const std::vector<StampedPose>& ref, const std::vector<StampedPose>& est,
                                double max_dt) {
  std::vector<PosePair> out;
  if (ref.empty()) return out;
  size_t j = 0;
  for (const StampedPose& e : est) {
    while (j + 1 < ref.size() && std::abs(ref[j + 1].t - e.t) <= std::abs(ref[j].t - e.t)) ++j;
    if (std::abs(ref[j].t - e.t) <= max_dt) out.push_back({ref[j].pose, e.pose, e.t});
  }
  return out;
}

AteResult absolute_trajectory_error(const std::vector<PosePair>& pairs, bool align) {
  if (pairs.size() < 3) throw std::invalid_argument("ATE: need at least 3 associated poses, got " +
                                                    std::to_string(pairs.size()));
  AteResult r;
  r.pairs = pairs.size();
  Eigen::Matrix3Xd src(3, pairs.size()), dst(3, pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    src.col(i) = pairs[i].est.position;
    dst.col(i) = pairs[i].ref.position;
  }
  if (align) r.alignment.matrix() = Eigen::umeyama(src, dst, false);
  std::vector<double> err(pairs.size());
  double sq = 0, sum = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    err[i] = (r.alignment * src.col(i) - dst.col(i)).norm();
    sq += err[i] * err[i];
    sum += err[i];
  }
  r.rmse = std::sqrt(sq / pairs.size());
  r.mean = sum / pairs.size();
  r.max = *std::max_element(err.begin(), err.end());
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  r.median = err[err.size() / 2];
  return r;
}

double path_length(const std::vector<PosePair>& pairs) {
  double len = 0;
  for (size_t i = 1; i < pairs.size(); ++i) len += (pairs[i].ref.position - pairs[i - 1].ref.position).norm();
  return len;
}

namespace {
// Reference path length up to each pair.
std::vector<double> distances(const std::vector<PosePair>& pairs) {
  std::vector<double> along(pairs.size(), 0.0);
  for (size_t i = 1; i < pairs.size(); ++i)
    along[i] = along[i - 1] + (pairs[i].ref.position - pairs[i - 1].ref.position).norm();
  return along;
}

// (Q_i^-1 Q_j)^-1 (P_i^-1 P_j): the estimate's motion i -> j seen from the reference's.
Iso3 relative_error(const PosePair& a, const PosePair& b) {
  return (a.ref.iso().inverse() * b.ref.iso()).inverse() * (a.est.iso().inverse() * b.est.iso());
}
}  // namespace

DriftResult kitti_drift(const std::vector<PosePair>& pairs, const std::vector<double>& lengths, size_t step) {
  const std::vector<double> along = distances(pairs);
  DriftResult r;
  double t_sum = 0, r_sum = 0;
  for (double len : lengths) {
    if (pairs.empty() || !(len > 0.0) || len > along.back()) continue;
    r.lengths.push_back(len);
    size_t j = 0;
    for (size_t i = 0; i < pairs.size(); i += std::max<size_t>(step, 1)) {
      j = std::max(j, i);
      while (j < pairs.size() && along[j] - along[i] < len) ++j;
      if (j >= pairs.size()) break;
      const Iso3 e = relative_error(pairs[i], pairs[j]);
      t_sum += e.translation().norm() / len;
      r_sum += Eigen::AngleAxisd(e.rotation()).angle() * 180.0 / M_PI / len;
      ++r.segments;
    }
  }
  if (r.segments == 0) throw std::invalid_argument("drift: the reference path is shorter than every segment length");
  r.trans_percent = 100.0 * t_sum / r.segments;
  r.rot_deg_per_m = r_sum / r.segments;
  return r;
}

RpeResult relative_pose_error(const std::vector<PosePair>& pairs, double delta) {
  if (!(delta > 0.0)) throw std::invalid_argument("RPE: delta must be > 0");
  const std::vector<double> along = distances(pairs);
  if (pairs.empty() || along.back() < delta)
    throw std::invalid_argument("RPE: reference path shorter than delta = " + std::to_string(delta) + " m");
  RpeResult r;
  double sq = 0, sum = 0, rsq = 0;
  size_t j = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    j = std::max(j, i);
    while (j < pairs.size() && along[j] - along[i] < delta) ++j;
    if (j >= pairs.size()) break;
    const Iso3 e = relative_error(pairs[i], pairs[j]);
    const double et = e.translation().norm();
    const double er = Eigen::AngleAxisd(e.rotation()).angle() * 180.0 / M_PI;
    sq += et * et;
    sum += et;
    rsq += er * er;
    ++r.pairs;
  }
  if (r.pairs == 0) throw std::invalid_argument("RPE: no pose pair is delta apart");
  r.trans_rmse = std::sqrt(sq / r.pairs);
  r.trans_mean = sum / r.pairs;
  r.rot_rmse_deg = std::sqrt(rsq / r.pairs);
  r.drift_percent = r.trans_mean / delta * 100.0;
  return r;
}

}  // namespace kestrel::odom
