// Adapter: the MARS core as the `odometry` slot's plugin `mars`.
#include <algorithm>
#include <chrono>
#include <memory>

#include "kestrel/slots/odometry.hpp"
#include "mars_odometry.hpp"
#include "pair_registration.hpp"

namespace {

using kestrel::mars::MarsConfig;

kestrel::ParamSchema mars_schema() {
  const MarsConfig d;
  kestrel::ParamSchema s;
  s.add_int("levels", d.grid.levels, "", 1, 8, "surfel map resolutions; each finer level halves cell size and extent")
      .add_double("coarsest_cell", d.grid.coarsest_cell, "m", 0.05, 10.0, "surfel cell side at the coarsest level")
      .add_int("cells_per_axis", d.grid.cells_per_axis, "", 8, 256, "cells per axis on every level (even)")
      .add_bool("drop_invalid", d.input.drop_invalid,
                "drop non-finite, zero and repeated returns instead of rejecting the sweep")
      .add_double("min_range", d.input.min_range, "m", 0.0, 10.0, "returns nearer than this are dropped (OS0: 0.3 m)")
      .add_vector("self_filter_min", {d.input.self_min.x(), d.input.self_min.y(), d.input.self_min.z()}, "m", 3,
                  std::nullopt, std::nullopt,
                  "airframe box in base_link, lower corner: returns inside it are the vehicle's own (no box if "
                  "any coordinate exceeds self_filter_max's)")
      .add_vector("self_filter_max", {d.input.self_max.x(), d.input.self_max.y(), d.input.self_max.z()}, "m", 3,
                  std::nullopt, std::nullopt, "airframe box in base_link, upper corner")
      .add_int("isolated_neighbours", d.input.isolated.min_neighbours, "", 0, 24,
               "drop returns with fewer neighbours than this within 3 azimuth steps at their range, as smoke and "
               "dust give (Dynamic Radius Outlier Removal, kestrel/isolated_returns.hpp; 0: keep all, DROR: 3)")
      .add_double("voxel_downsample", d.input.voxel, "m", 0.0, 5.0,
                  "keep one return per voxel of this size before building surfels (0: all)")
      .add_int("window_scans", d.window_scans, "", 1, 20, "scans registered together in the sliding window (the MARS authors' 3)")
      .add_double("knot_spacing", d.knot_spacing, "s", 0.01, 1.0, "continuous-time spline knot spacing")
      .add_int("segments", d.segments, "", 1, 128, "intra-scan time segments with their own surfels")
      .add_int("min_surfel_points", d.min_surfel_points, "", 3, 10000, "points a cell needs to form a surfel")
      .add_int("max_keyframes", d.max_keyframes, "", 1, 100, "keyframes in the local surfel map")
      .add_double("keyframe_distance", d.keyframe_distance, "m", 0.01, 100.0, "travel before a new keyframe (the MARS authors' 1 m)")
      .add_double("keyframe_angle", d.keyframe_angle, "rad", 0.01, 3.14, "rotation before a new keyframe")
      .add_enum("robust_loss", "cauchy", {"cauchy", "huber", "none"}, "robust loss on surfel residuals")
      .add_double("loss_scale", d.loss_scale, "", 0.1, 100.0, "robust loss scale in Mahalanobis sigmas")
      .add_int("iterations", d.iterations, "", 1, 50, "association and relinearisation rounds per scan, at most (the MARS authors' 3)")
      .add_int("solver_iterations", d.solver_iterations, "", 1, 100, "Ceres iterations per round")
      .add_double("convergence_position", d.convergence_position, "m", 0.0, 1.0,
                  "rounds stop once one moves the newest pose by less than this and convergence_rotation "
                  "(0: always run all iterations)")
      .add_double("convergence_rotation", d.convergence_rotation, "rad", 0.0, 1.0,
                  "rotation part of the rounds' early exit (see convergence_position)")
      .add_int("basin_steps", d.basin_steps, "", 0, 100,
               "Gauss-Newton steps per level of the coarse-to-fine alignment that brings a poor prediction "
               "into the rounds' basin (0: none)")
      .add_double("basin_radius", d.basin_radius, "m", 0.05, 20.0,
                  "association search radius of the coarse alignment on the coarsest level")
      .add_double("surfel_noise_floor", d.surfel_noise_floor, "m", 0.001, 1.0, "std added to surfel covariances")
      .add_double("extent_weight", d.extent_weight, "", 0.0, 1.0,
                  "weight of a surfel pair's residual along its extended (in-plane) directions: 1 MARS as "
                  "published, 0 plane-to-plane (where the beams fell in a cell pulls the pose towards not moved)")
      .add_double("smoothness_position", d.smoothness_position, "m", 1e-4, 10.0,
                  "std of the spline's second difference (motion prior), position")
      .add_double("smoothness_rotation", d.smoothness_rotation, "rad", 1e-4, 10.0,
                  "std of the spline's second difference (motion prior), rotation")
      .add_double("smoothness_loss", d.smoothness_loss, "", 0.0, 100.0,
                  "Huber scale of the motion prior in its sigmas: beyond it the data win (0: quadratic, as in flight)")
      .add_double("imu_tilt_std", d.imu_tilt_std, "rad", 0.0, 1.0,
                  "std of the IMU's roll/pitch as a prior on the trajectory (0: LiDAR only)")
      .add_bool("imu_rotation_prediction", d.imu_rotation_prediction,
                "predict the rotation between sweeps from the gyro instead of a constant rate")
      .add_double("residual_correlation", d.residual_correlation, "", 1.0, 1000.0,
                  "surfel residuals that count as one independent measurement in the reported covariance "
                  "(calibrated by NEES on simulated pairs)")
      .add_double("degeneracy_ratio", d.degeneracy_ratio, "", 1e-6, 0.99,
                  "min/max information eigenvalue ratio below which geometry is degenerate")
      .add_bool("degenerate_prior", d.degenerate_prior,
                "along the translation directions the last sweep left unlocalizable, the estimator's position is a "
                "prior of the solve in place of the constant-velocity prediction (only the pairs that constrain them strongly count there)")
      .add_double("degenerate_prior_sigma", d.degenerate_prior_sigma, "m", 1e-4, 10.0,
                  "standard deviation of that prior at the sweep's end")
      .add_bool("held_axis_from_scans", d.held_axis_from_scans,
                "along a direction held to the estimator's position, report where the sweep's own pairs place the "
                "pose (one Gauss-Newton step of theirs from the held solution), not the held position: that is the "
                "estimator's own prediction, and fused at the scans' covariance it would confirm its own drift")
      .add_double("held_axis_max_step", d.held_axis_max_step, "m", 1e-3, 10.0,
                  "the furthest that step moves the reported pose from the held one; it is taken only where the "
                  "pairs' sd along the direction is within this too")
      .add_bool("drop_weak_terms", d.drop_weak_terms,
                "along translation directions the last sweep left unlocalizable, count only the surfel pairs "
                "that constrain them strongly (X-ICP's localizability), and of a line pair only its narrowest "
                "direction: a tunnel's wall pairs and its beams' traces each pull a little towards \"not moved\" "
                "along its axis")
      .add_int("threads", d.threads, "", 1, 64, "Ceres solver threads")
      .add_int("workers", d.workers, "", 1, 64,
               "threads that build surfels, associate and deskew a sweep, the odometry's own included "
               "(any count gives the same estimate)")
      .add_int("stream_nice", d.stream_nice, "", 0, 19,
               "nice increment of the thread that builds the next sweep's surfels while it is fired "
               "(fills idle time; the estimate is the same)");
  return s;
}

class MarsPlugin : public kestrel::Odometry {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    MarsConfig c;
    c.grid.levels = static_cast<int>(p.get_int("levels"));
    c.grid.coarsest_cell = p.get_double("coarsest_cell");
    c.grid.cells_per_axis = static_cast<int>(p.get_int("cells_per_axis"));
    c.input.drop_invalid = p.get_bool("drop_invalid");
    c.input.min_range = p.get_double("min_range");
    const std::vector<double>& lo = p.get_vector("self_filter_min");
    const std::vector<double>& hi = p.get_vector("self_filter_max");
    c.input.self_min = kestrel::Vec3(lo[0], lo[1], lo[2]);
    c.input.self_max = kestrel::Vec3(hi[0], hi[1], hi[2]);
    c.input.voxel = p.get_double("voxel_downsample");
    c.input.isolated.min_neighbours = static_cast<int>(p.get_int("isolated_neighbours"));
    c.window_scans = static_cast<int>(p.get_int("window_scans"));
    c.knot_spacing = p.get_double("knot_spacing");
    c.segments = static_cast<int>(p.get_int("segments"));
    c.min_surfel_points = static_cast<int>(p.get_int("min_surfel_points"));
    c.max_keyframes = static_cast<int>(p.get_int("max_keyframes"));
    c.keyframe_distance = p.get_double("keyframe_distance");
    c.keyframe_angle = p.get_double("keyframe_angle");
    c.loss = kestrel::mars::parse_robust_loss(p.get_string("robust_loss"));
    c.loss_scale = p.get_double("loss_scale");
    c.iterations = static_cast<int>(p.get_int("iterations"));
    c.solver_iterations = static_cast<int>(p.get_int("solver_iterations"));
    c.convergence_position = p.get_double("convergence_position");
    c.convergence_rotation = p.get_double("convergence_rotation");
    c.basin_steps = static_cast<int>(p.get_int("basin_steps"));
    c.basin_radius = p.get_double("basin_radius");
    c.smoothness_loss = p.get_double("smoothness_loss");
    c.surfel_noise_floor = p.get_double("surfel_noise_floor");
    c.extent_weight = p.get_double("extent_weight");
    c.smoothness_position = p.get_double("smoothness_position");
    c.smoothness_rotation = p.get_double("smoothness_rotation");
    c.imu_tilt_std = p.get_double("imu_tilt_std");
    c.imu_rotation_prediction = p.get_bool("imu_rotation_prediction");
    c.residual_correlation = p.get_double("residual_correlation");
    c.degeneracy_ratio = p.get_double("degeneracy_ratio");
    c.degenerate_prior = p.get_bool("degenerate_prior");
    c.degenerate_prior_sigma = p.get_double("degenerate_prior_sigma");
    c.held_axis_from_scans = p.get_bool("held_axis_from_scans");
    c.held_axis_max_step = p.get_double("held_axis_max_step");
    c.drop_weak_terms = p.get_bool("drop_weak_terms");
    c.threads = static_cast<int>(p.get_int("threads"));
    c.workers = static_cast<int>(p.get_int("workers"));
    c.stream_nice = static_cast<int>(p.get_int("stream_nice"));
    core_ = std::make_unique<kestrel::mars::MarsOdometry>(c, ctx.lidar_extrinsic());
    cfg_ = c;
    T_base_lidar_ = ctx.lidar_extrinsic();
    ctx_ = &ctx;
  }

  std::optional<kestrel::OdometryEstimate> on_scan(const kestrel::Scan& scan) override {
    const auto t0 = std::chrono::steady_clock::now();
    kestrel::OdometryEstimate est = core_->process(scan);
    times_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (est.degenerate) {
      ++degenerate_;
      if (ctx_) ctx_->log(kestrel::LogLevel::Warn, "mars: degenerate geometry: " + est.note);
    }
    return est;
  }

  void on_scan_progress(const kestrel::ScanProgress& progress) override {
    if (core_) core_->offer(progress);
  }

  void on_imu(const kestrel::ImuSample& imu) override { core_->add_imu(imu); }
  void on_state(const kestrel::VehicleState& state) override { core_->set_state_prior(state); }

  bool deskewed_last_scan(const kestrel::Scan& scan, std::vector<kestrel::Vec3f>* points) const override {
    if (!core_ || !points) return false;
    *points = core_->deskewed_last_scan(scan);
    return true;
  }

  std::optional<kestrel::OdometryEstimate> register_scans(const kestrel::Scan& target, const kestrel::Scan& source,
                                                         const kestrel::Pose& initial,
                                                         std::vector<kestrel::Vec3f>* source_in_target) override {
    const kestrel::mars::PairRegistration r =
        kestrel::mars::register_pair(cfg_, T_base_lidar_, target, source, initial.iso(), source_in_target);
    kestrel::OdometryEstimate est;
    est.t = source.stamp;
    est.pose = kestrel::Pose::from_iso(r.T_target_source);
    est.covariance = r.covariance;
    est.degenerate = r.degenerate;
    est.note = r.note;
    return est;
  }

  kestrel::Json report() const override {
    kestrel::Json j = kestrel::Json::object();
    j["scans"] = times_ms_.size();
    j["degenerate_scans"] = degenerate_;
    if (core_) {
      j["keyframes"] = core_->keyframes_added();
      // Of scans * segments: how much surfel building the stream took off the odometry's critical path.
      j["streamed_segments"] = core_->stream().segments_taken();
      // Sweeps whose prediction was outside the rounds' basin (coarse_align.hpp).
      j["coarse_corrections"] = core_->coarse_corrections();
      j["coarse_checks"] = core_->coarse_checks();
      const kestrel::odom::FilterCounts& f = core_->filtered();
      j["dropped_returns"] = {{"invalid", f.invalid}, {"near", f.near}, {"airframe", f.airframe}, {"isolated", f.isolated}, {"voxel", f.voxel}};
    }
    if (!times_ms_.empty()) {
      // The tail matters as much as the median: the loop waits for the slowest
      // sweeps (keyframes, map recentring), not for the typical one.
      std::vector<double> t = times_ms_;
      std::sort(t.begin(), t.end());
      j["median_scan_ms"] = t[t.size() / 2];
      j["p95_scan_ms"] = t[std::min(t.size() - 1, t.size() * 95 / 100)];
      j["max_scan_ms"] = t.back();
    }
    return j;
  }

 private:
  std::unique_ptr<kestrel::mars::MarsOdometry> core_;
  MarsConfig cfg_;
  kestrel::Iso3 T_base_lidar_ = kestrel::Iso3::Identity();
  kestrel::Context* ctx_ = nullptr;
  std::vector<double> times_ms_;
  int degenerate_ = 0;
};

}  // namespace

KESTREL_PLUGIN(odometry, mars, "1.0.0", "MARS multi-resolution surfel odometry, continuous-time B-spline window",
               MarsPlugin, mars_schema)
