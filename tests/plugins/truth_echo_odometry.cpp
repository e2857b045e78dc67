// Test odometry `truth_echo`: the testbed's true pose relative to the start,
// until `stop_at` (to trip the odometry watchdog in tests).
#include "kestrel/slots/odometry.hpp"

namespace {

class TruthEcho final : public kestrel::Odometry {
 public:
  void configure(const kestrel::Params& p, kestrel::Context& ctx) override {
    if (!ctx.ground_truth()) throw std::runtime_error("truth_echo needs ground truth");
    gt_ = ctx.ground_truth();
    ctx_ = &ctx;
    log_scans_ = p.get_bool("log_scans");
    stop_at_ = p.get_double("stop_at");
    jump_at_ = p.get_double("jump_at");
  }
  std::optional<kestrel::OdometryEstimate> on_scan(const kestrel::Scan& scan) override {
    if (scan.points.empty()) throw std::invalid_argument("empty scan");
    if (scan.end_time() >= stop_at_) return std::nullopt;
    kestrel::OdometryEstimate e;
    e.t = scan.end_time();
    e.pose = gt_->truth_at(e.t).pose;
    if (log_scans_) ctx_->log(kestrel::LogLevel::Warn, "truth_echo: sweep " + std::to_string(scan.seq));
    if (e.t >= jump_at_) e.pose.position.x() += 3.0;
    return e;
  }

 private:
  const kestrel::GroundTruthSource* gt_ = nullptr;
  kestrel::Context* ctx_ = nullptr;
  bool log_scans_ = false;
  double stop_at_ = 1e9, jump_at_ = 1e9;
};

kestrel::ParamSchema schema() {
  return kestrel::ParamSchema()
      .add_bool("log_scans", false, "warn once per sweep (where worker log lines land in the recording)")
      .add_double("stop_at", 1e9, "s", 0, std::nullopt, "stop publishing at this time (fault injection)")
      .add_double("jump_at", 1e9, "s", 0, std::nullopt, "add a 3 m jump from this time on (fault injection)");
}

}  // namespace

KESTREL_PLUGIN_IMPL(odometry, truth_echo, "1.0.0", "Test odometry echoing the testbed's truth (tests only)", TruthEcho,
                    schema, kestrel::kNeedsGroundTruth)
