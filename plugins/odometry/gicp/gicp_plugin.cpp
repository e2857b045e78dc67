// Adapter: the PCL GICP baseline as the `odometry` slot's plugin `gicp`.
#include <algorithm>
#include <chrono>
#include <memory>

#include "gicp_odometry.hpp"
#include "kestrel/slots/odometry.hpp"

namespace {

using kestrel::gicp::GicpConfig;

kestrel::ParamSchema gicp_schema() {
  const GicpConfig d;
  kestrel::ParamSchema s;
  s.add_double("scan_voxel", d.scan_voxel, "m", 0.01, 5.0, "voxel filter of the registered sweep")
      .add_double("map_voxel", d.map_voxel, "m", 0.01, 5.0, "voxel filter of the local map")
      .add_double("max_correspondence", d.max_correspondence, "m", 0.05, 20.0, "GICP correspondence distance gate")
      .add_int("max_iterations", d.max_iterations, "", 1, 500, "GICP iterations per scan")
      .add_int("k_correspondences", d.k_correspondences, "", 5, 100, "neighbours for GICP covariances and normals")
      .add_double("transformation_epsilon", d.transformation_epsilon, "", 1e-12, 1e-2, "GICP convergence threshold")
      .add_double("keyframe_distance", d.keyframe_distance, "m", 0.01, 100.0, "travel before a new keyframe")
      .add_double("keyframe_angle", d.keyframe_angle, "rad", 0.01, 3.14, "rotation before a new keyframe")
      .add_int("max_keyframes", d.max_keyframes, "", 1, 100, "keyframes in the local map")
      .add_double("degeneracy_ratio", d.degeneracy_ratio, "", 1e-6, 0.99,
                  "min/max information eigenvalue ratio below which geometry is degenerate");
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
    c.keyframe_distance = p.get_double("keyframe_distance");
    c.keyframe_angle = p.get_double("keyframe_angle");
    c.max_keyframes = static_cast<int>(p.get_int("max_keyframes"));
    c.degeneracy_ratio = p.get_double("degeneracy_ratio");
    core_ = std::make_unique<kestrel::gicp::GicpOdometry>(c, ctx.lidar_extrinsic());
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
  kestrel::Context* ctx_ = nullptr;
  std::vector<double> times_ms_;
  int degenerate_ = 0;
};

}  // namespace

KESTREL_PLUGIN(odometry, gicp, "1.0.0", "PCL GICP scan-to-local-map odometry (baseline)", GicpPlugin, gicp_schema)
