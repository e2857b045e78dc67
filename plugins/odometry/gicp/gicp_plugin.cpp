// Adapter: the PCL GICP baseline as the `odometry` slot's plugin `gicp`.
#include <algorithm>
#include <chrono>
#include <memory>

#include "gicp_odometry.hpp"
#include "gicp_pair.hpp"
#include "kestrel/slots/odometry.hpp"

namespace {

using kestrel::gicp::GicpConfig;

kestrel::ParamSchema gicp_schema() {
  const GicpConfig d;
  kestrel::ParamSchema s;
  s.add_double("scan_voxel", d.scan_voxel, "m", 0.01, 5.0, "voxel filter of the registered sweep")
      .add_double("map_voxel", d.map_voxel, "m", 0.01, 5.0, "voxel filter of the local map")
      .add_double("max_correspondence", d.max_correspondence, "m", 0.05, 20.0, "GICP correspondence distance gate")
      .add_int("max_iterations", d.max_iterations, "", 1, 500,
               "GICP iterations per alignment (a sweep gets deskew_passes alignments)")
      .add_int("k_correspondences", d.k_correspondences, "", 5, 100, "neighbours for GICP covariances and normals")
      .add_double("transformation_epsilon", d.transformation_epsilon, "m", 1e-12, 1e-2,
                  "GICP stops once an iteration changes the translation by less than this (and the rotation by less "
                  "than rotation_epsilon); stopping at max_iterations instead counts as not converged")
      .add_double("rotation_epsilon", d.rotation_epsilon, "", 1e-12, 1e-1,
                  "largest change of a rotation-matrix entry in GICP's last iteration for convergence")
      .add_double("min_inlier_ratio", d.min_inlier_ratio, "", 0.0, 1.0,
                  "fraction of the aligned sweep (or pair source) within max_correspondence of the map (or pair "
                  "target) below which the alignment is rejected: the pose is then the prediction (or the guess), "
                  "flagged degenerate")
      .add_double("max_inlier_rms", d.max_inlier_rms, "m", 1e-3, 10.0,
                  "point-to-plane RMS of those inliers above which the alignment is rejected (it grows with "
                  "max_correspondence: raise both together)")
      .add_double("point_noise", d.point_noise, "m", 1e-4, 1.0,
                  "1-sigma of a residual along a plane normal, the weight of the information matrix (built from the "
                  "final correspondences in GICP's metric)")
      .add_int("deskew_passes", d.deskew_passes, "", 1, 5,
               "alignments per sweep: each after the first re-deskews the sweep with the motion the previous one "
               "found (1: deskew with the previous sweeps' motion only)")
      .add_double("keyframe_distance", d.keyframe_distance, "m", 0.01, 100.0, "travel before a new keyframe")
      .add_double("keyframe_angle", d.keyframe_angle, "rad", 0.01, 3.14, "rotation before a new keyframe")
      .add_int("max_keyframes", d.max_keyframes, "", 1, 100, "keyframes in the local map")
      .add_double("degeneracy_ratio", d.degeneracy_ratio, "", 1e-6, 0.99,
                  "min/max information eigenvalue ratio below which geometry is degenerate")
      // Pair registration only (register_scans; see GicpConfig): GICP's basin
      // is about max_correspondence wide, too narrow for a guess 1 m and 15
      // degrees off, so a pair is aligned coarse to fine, from three starts.
      .add_int("pair_coarse_stages", d.pair_coarse_stages, "", 0, 5,
               "pair registration: coarser alignments before the configured one, each from the previous result, "
               "from pair_coarse_voxel / pair_coarse_correspondence geometrically towards the configured voxels and "
               "gate (0: one alignment, GICP's own basin of about max_correspondence)")
      .add_double("pair_coarse_voxel", d.pair_coarse_voxel, "m", 0.01, 10.0,
                  "pair registration: voxel filter of both clouds at the first, coarsest stage")
      .add_double("pair_coarse_correspondence", d.pair_coarse_correspondence, "m", 0.05, 20.0,
                  "pair registration: GICP correspondence gate at the first stage (the basin it opens)")
      .add_double("pair_yaw_start", d.pair_yaw_start, "rad", 0.0, 3.14,
                  "pair registration: also start from the guess turned by +- this about the vertical through the "
                  "source sensor (a street lets a source turned 15 degrees slide along it); the start whose final "
                  "alignment keeps the most of the source wins (0: the guess alone)");
  return s;
}

class GicpPlugin : public kestrel::Odometry {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    GicpConfig c;
    c.scan_voxel = p.get_double("scan_voxel");
    c.map_voxel = p.get_double("map_voxel");
    c.max_correspondence = p.get_double("max_correspondence");
    c.max_iterations = static_cast<int>(p.get_int("max_iterations"));
    c.k_correspondences = static_cast<int>(p.get_int("k_correspondences"));
    c.transformation_epsilon = p.get_double("transformation_epsilon");
    c.rotation_epsilon = p.get_double("rotation_epsilon");
    c.min_inlier_ratio = p.get_double("min_inlier_ratio");
    c.max_inlier_rms = p.get_double("max_inlier_rms");
    c.point_noise = p.get_double("point_noise");
    c.deskew_passes = static_cast<int>(p.get_int("deskew_passes"));
    c.keyframe_distance = p.get_double("keyframe_distance");
    c.keyframe_angle = p.get_double("keyframe_angle");
    c.max_keyframes = static_cast<int>(p.get_int("max_keyframes"));
    c.degeneracy_ratio = p.get_double("degeneracy_ratio");
    c.pair_coarse_stages = static_cast<int>(p.get_int("pair_coarse_stages"));
    c.pair_coarse_voxel = p.get_double("pair_coarse_voxel");
    c.pair_coarse_correspondence = p.get_double("pair_coarse_correspondence");
    c.pair_yaw_start = p.get_double("pair_yaw_start");
    core_ = std::make_unique<kestrel::gicp::GicpOdometry>(c, ctx.lidar_extrinsic());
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
      if (ctx_) ctx_->log(kestrel::LogLevel::Warn, "gicp: degenerate geometry: " + est.note);
    }
    return est;
  }

  void on_imu(const kestrel::ImuSample& imu) override { core_->add_imu(imu); }

  bool deskewed_last_scan(const kestrel::Scan& /*scan: GICP deskews every sweep as it registers it*/,
                          std::vector<kestrel::Vec3f>* points) const override {
    if (!core_ || !points) return false;
    *points = core_->deskewed_last_scan();
    return true;
  }

  // Its own GICP and target (gicp_pair.hpp): the sequence of on_scan() is untouched.
  std::optional<kestrel::OdometryEstimate> register_scans(const kestrel::Scan& target, const kestrel::Scan& source,
                                                          const kestrel::Pose& initial,
                                                          std::vector<kestrel::Vec3f>* source_in_target) override {
    return kestrel::gicp::register_pair(cfg_, T_base_lidar_, target, source, initial.iso(), source_in_target);
  }

  kestrel::Json report() const override {
    kestrel::Json j = kestrel::Json::object();
    j["scans"] = times_ms_.size();
    j["degenerate_scans"] = degenerate_;
    if (core_) j["keyframes"] = core_->keyframes_added();
    if (!times_ms_.empty()) {
      std::vector<double> t = times_ms_;
      std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
      j["median_scan_ms"] = t[t.size() / 2];
    }
    return j;
  }

 private:
  std::unique_ptr<kestrel::gicp::GicpOdometry> core_;
  GicpConfig cfg_;
  kestrel::Iso3 T_base_lidar_ = kestrel::Iso3::Identity();
  kestrel::Context* ctx_ = nullptr;
  std::vector<double> times_ms_;
  int degenerate_ = 0;
};

}  // namespace

KESTREL_PLUGIN(odometry, gicp, "1.0.0", "PCL GICP scan-to-local-map odometry (baseline)", GicpPlugin, gicp_schema)
