#pragma once
// The `estimation` slot around a filter core (ekf::Ekf, eskf::Eskf): inputs
// stamped with the executive's clock, rejections counted and logged (the
// first ten, then one in a hundred), health changes logged. A plugin derives
// from it, builds its core in configure() with set_core(), and adds report().
//
// Core: add_imu(ImuSample, now), add_odometry(OdometryEstimate, now) ->
// InputResult; state(t) -> VehicleState; health(now) -> FilterHealth.
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "filter_health.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/slots/estimation.hpp"

namespace kestrel::estimation {

/// The parameters every filter config has (history_length, odom_timeout,
/// imu_timeout, max_future, gravity) in its schema, with `d`'s defaults.
template <class Config>
ParamSchema& add_input_timing(ParamSchema& s, const Config& d) {
  return s
      .add_double("history_length", d.history_length, "s", 0.05, 30.0,
                  "inputs kept to re-apply late odometry; older inputs are rejected")
      .add_double("odom_timeout", d.odom_timeout, "s", 0.05, 60.0, "odometry gap that makes the health not ok")
      .add_double("imu_timeout", d.imu_timeout, "s", 0.01, 60.0, "IMU gap that makes the health not ok")
      .add_double("max_future", d.max_future, "s", 0.0, 10.0, "inputs stamped further ahead of the clock are rejected")
      .add_double("gravity", d.gravity, "m/s^2", 9.7, 9.9, "gravity in the map frame");
}

/// Reads what add_input_timing declared into `c`.
template <class Config>
void read_input_timing(const Params& p, Config& c) {
  c.history_length = p.get_double("history_length");
  c.odom_timeout = p.get_double("odom_timeout");
  c.imu_timeout = p.get_double("imu_timeout");
  c.max_future = p.get_double("max_future");
  c.gravity = p.get_double("gravity");
}

template <class Core>
class FilterPlugin : public Estimation {
 public:
  /// `name`: the plugin's name, the prefix of its log lines.
  explicit FilterPlugin(std::string name) : name_(std::move(name)) {}

  void on_imu(const ImuSample& imu) override {
    require_configured();
    log_rejection(core_->add_imu(imu, ctx_->now()));
  }

  void on_odometry(const OdometryEstimate& odom) override {
    require_configured();
    log_rejection(core_->add_odometry(odom, ctx_->now()));
    check_health();
  }

  VehicleState state(double t) override {
    require_configured();
    check_health();
    return core_->state(t);
  }

  EstimatorHealth health() const override {
    if (!core_) return {false, -1.0, 0, name_ + ": not configured"};
    const FilterHealth h = core_->health(ctx_->now());
    return {h.ok, h.last_odometry_t, h.rejected, h.reason};
  }

 protected:
  void set_core(std::unique_ptr<Core> core, Context& ctx) {
    core_ = std::move(core);
    ctx_ = &ctx;
  }
  const Core* core() const { return core_.get(); }

 private:
  void require_configured() const {
    if (!core_) throw std::logic_error(name_ + ": used before configure()");
  }

  void log_rejection(const InputResult& r) {
    if (r.accepted) return;
    ++logged_rejections_;
    if (logged_rejections_ <= 10 || logged_rejections_ % 100 == 0)
      ctx_->log(LogLevel::Warn, name_ + ": input rejected (" + std::to_string(logged_rejections_) +
                                    " so far): " + r.reason);
  }

  void check_health() {
    const FilterHealth h = core_->health(ctx_->now());
    if (h.ok != was_ok_) {
      ctx_->log(h.ok ? LogLevel::Info : LogLevel::Warn, name_ + (h.ok ? ": healthy" : ": " + h.reason));
      was_ok_ = h.ok;
    }
  }

  std::string name_;
  std::unique_ptr<Core> core_;
  Context* ctx_ = nullptr;
  long logged_rejections_ = 0;
  bool was_ok_ = false;
};

}  // namespace kestrel::estimation
