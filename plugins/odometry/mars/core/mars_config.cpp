#include "mars_config.hpp"

#include <cmath>
#include <stdexcept>

namespace kestrel::mars {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("mars config: " + what);
}
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

void MarsConfig::validate() const {
  grid.validate();
  input.validate();
  require(window_scans >= 1 && window_scans <= 20, "window_scans must be in [1, 20]");
  require(positive(knot_spacing), "knot_spacing must be > 0");
  require(segments >= 1 && segments <= 128, "segments must be in [1, 128]");
  require(min_surfel_points >= 3, "min_surfel_points must be >= 3 (a covariance needs them)");
  require(max_keyframes >= 1, "max_keyframes must be >= 1");
  require(positive(keyframe_distance), "keyframe_distance must be > 0");
  require(positive(keyframe_angle), "keyframe_angle must be > 0");
  require(positive(loss_scale), "loss_scale must be > 0");
  require(iterations >= 1, "iterations must be >= 1");
  require(solver_iterations >= 1, "solver_iterations must be >= 1");
  require(std::isfinite(convergence_position) && convergence_position >= 0.0,
          "convergence_position must be >= 0 (0: run every round)");
  require(std::isfinite(convergence_rotation) && convergence_rotation >= 0.0,
          "convergence_rotation must be >= 0 (0: run every round)");
  require(basin_steps >= 0 && basin_steps <= 100, "basin_steps must be in [0, 100] (0: no coarse alignment)");
  require(positive(basin_radius), "basin_radius must be > 0");
  require(std::isfinite(smoothness_loss) && smoothness_loss >= 0.0, "smoothness_loss must be >= 0 (0: quadratic)");
  require(positive(surfel_noise_floor), "surfel_noise_floor must be > 0");
  require(extent_weight >= 0.0 && extent_weight <= 1.0, "extent_weight must be in [0, 1]");
  require(positive(smoothness_position) && positive(smoothness_rotation), "smoothness std must be > 0");
  require(std::isfinite(imu_tilt_std) && imu_tilt_std >= 0.0, "imu_tilt_std must be >= 0 (0 disables the IMU prior)");
  require(std::isfinite(residual_correlation) && residual_correlation >= 1.0, "residual_correlation must be >= 1");
  require(degeneracy_ratio > 0.0 && degeneracy_ratio < 1.0, "degeneracy_ratio must be in (0, 1)");
  require(positive(degenerate_prior_sigma), "degenerate_prior_sigma must be > 0");
  require(positive(held_axis_max_step), "held_axis_max_step must be > 0");
  require(threads >= 1, "threads must be >= 1");
  require(workers >= 1, "workers must be >= 1");
  require(stream_nice >= 0 && stream_nice <= 19, "stream_nice must be in [0, 19]");
}

RobustLoss parse_robust_loss(const std::string& name) {
  if (name == "cauchy") return RobustLoss::Cauchy;
  if (name == "huber") return RobustLoss::Huber;
  if (name == "none") return RobustLoss::None;
  throw std::invalid_argument("mars config: robust loss must be cauchy, huber or none, got '" + name + "'");
}

}  // namespace kestrel::mars
