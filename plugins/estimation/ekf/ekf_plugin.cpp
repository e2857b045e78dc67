// Adapter: the EKF core as the `estimation` slot plugin.
#include <cmath>
#include <memory>

#include "ekf.hpp"
#include "kestrel/plugin.hpp"
#include "filter_plugin.hpp"

namespace kestrel {
namespace {

ParamSchema ekf_schema() {
  const ekf::EkfConfig d;
  ParamSchema s = ParamSchema()
      .add_double("jerk_noise", d.jerk_noise, "m/s^3/sqrt(Hz)", 1e-3, 1e3, "white-jerk process noise density")
      .add_double("accel_bias_walk", d.accel_bias_walk, "m/s^2/sqrt(s)", 0.0, 1.0,
                  "random walk of the accelerometer bias (0: constant bias)")
      .add_double("accel_noise", d.accel_noise, "m/s^2", 1e-4, 10.0, "1-sigma noise of one specific-force sample")
      .add_double("tilt_noise", d.tilt_noise, "rad", 0.0, 0.5, "1-sigma roll/pitch error of the IMU attitude")
      .add_bool("use_odometry_covariance", d.use_odometry_covariance,
                "take the odometry position noise from its covariance (else odom_position_noise)")
      .add_double("odom_position_floor", d.odom_position_floor, "m", 0.0, 1.0,
                  "lower bound of the odometry position 1-sigma when its covariance is used (scan-registration "
                  "covariances are far too small)")
      .add_double("odom_position_noise", d.odom_position_noise, "m", 1e-4, 10.0,
                  "1-sigma odometry position noise if its covariance is not used")
      .add_double("init_position_sigma", d.init_position_sigma, "m", 0.0, 100.0,
                  "initial position uncertainty beyond the first odometry's")
      .add_double("init_velocity_sigma", d.init_velocity_sigma, "m/s", 1e-4, 100.0,
                  "initial velocity uncertainty (the filter starts at rest)")
      .add_double("init_accel_sigma", d.init_accel_sigma, "m/s^2", 1e-4, 100.0, "initial acceleration uncertainty")
      .add_double("init_bias_sigma", d.init_bias_sigma, "m/s^2", 0.0, 10.0, "initial accelerometer-bias uncertainty")
      .add_enum("yaw_offset_mode", "estimate", {"estimate", "fixed"},
                "map-minus-IMU yaw: learned from odometry orientations, or fixed at yaw_offset")
      .add_double("yaw_offset", d.yaw_offset, "rad", -M_PI, M_PI, "map yaw minus IMU yaw (fixed, or initial guess)")
      .add_double("yaw_offset_walk", d.yaw_offset_walk, "rad/sqrt(s)", 0.0, 1.0, "drift of the IMU's yaw reference")
      .add_double("imu_yaw_noise", d.imu_yaw_noise, "rad", 1e-5, 1.0, "1-sigma yaw noise of one IMU attitude sample");
  return estimation::add_input_timing(s, d);  // history, timeouts, clock guard, gravity
}

class EkfPlugin final : public estimation::FilterPlugin<ekf::Ekf> {
 public:
  EkfPlugin() : FilterPlugin("ekf") {}

  void configure(const Params& p, Context& ctx) override {
    ekf::EkfConfig c;
    c.jerk_noise = p.get_double("jerk_noise");
    c.accel_bias_walk = p.get_double("accel_bias_walk");
    c.accel_noise = p.get_double("accel_noise");
    c.tilt_noise = p.get_double("tilt_noise");
    c.use_odometry_covariance = p.get_bool("use_odometry_covariance");
    c.odom_position_floor = p.get_double("odom_position_floor");
    c.odom_position_noise = p.get_double("odom_position_noise");
    c.init_position_sigma = p.get_double("init_position_sigma");
    c.init_velocity_sigma = p.get_double("init_velocity_sigma");
    c.init_accel_sigma = p.get_double("init_accel_sigma");
    c.init_bias_sigma = p.get_double("init_bias_sigma");
    c.yaw_offset_mode =
        p.get_string("yaw_offset_mode") == "fixed" ? ekf::YawOffsetMode::Fixed : ekf::YawOffsetMode::Estimate;
    c.yaw_offset = p.get_double("yaw_offset");
    c.yaw_offset_walk = p.get_double("yaw_offset_walk");
    c.imu_yaw_noise = p.get_double("imu_yaw_noise");
    estimation::read_input_timing(p, c);
    set_core(std::make_unique<ekf::Ekf>(c), ctx);  // validates
  }

  Json report() const override {
    if (!core()) return Json::object();
    const auto& c = core()->counters();
    return Json{{"imu_accepted", c.imu_accepted},
                {"odometry_accepted", c.odometry_accepted},
                {"imu_rejected", c.imu_rejected},
                {"odometry_rejected", c.odometry_rejected},
                {"late_inputs", c.late_inputs},
                {"reapplied", c.reapplied},
                {"yaw_offset_rad", core()->yaw_offset().value},
                {"last_rejection", core()->last_rejection()}};
  }
};

}  // namespace
}  // namespace kestrel

KESTREL_PLUGIN(estimation, ekf, "1.0.0", "EKF: LiDAR position + IMU attitude and acceleration -> state at 50 Hz",
               kestrel::EkfPlugin, kestrel::ekf_schema)
