// Adapter: the error-state EKF core as the `estimation` slot plugin.
#include <cmath>
#include <memory>

#include "eskf.hpp"
#include "kestrel/plugin.hpp"
#include "filter_plugin.hpp"

namespace kestrel {
namespace {

ParamSchema eskf_schema() {
  const eskf::EskfConfig d;
  ParamSchema s = ParamSchema()
      .add_double("accel_noise", d.accel_noise, "m/s^2/sqrt(Hz)", 1e-4, 10.0,
                  "accelerometer white-noise density, the frame's vibration included")
      .add_double("gyro_noise", d.gyro_noise, "rad/s/sqrt(Hz)", 1e-5, 1.0, "gyro white-noise density")
      .add_double("accel_bias_walk", d.accel_bias_walk, "m/s^3/sqrt(Hz)", 0.0, 1.0,
                  "random walk of the accelerometer bias (0: constant bias)")
      .add_double("gyro_bias_walk", d.gyro_bias_walk, "rad/s^2/sqrt(Hz)", 0.0, 0.1,
                  "random walk of the gyro bias (0: constant bias)")
      .add_bool("use_attitude", d.use_attitude,
                "fuse the flight controller's attitude as a roll/pitch measurement (false: LiDAR and gyro alone)")
      .add_double("attitude_noise", d.attitude_noise, "rad", 1e-4, 0.5,
                  "roll/pitch 1-sigma of the flight controller's attitude when a sample does not report it")
      .add_double("attitude_correlation", d.attitude_correlation, "s", 0.0, 60.0,
                  "correlation time of the attitude's error: one sample per 2x this counts as independent")
      .add_bool("use_odometry_covariance", d.use_odometry_covariance,
                "take the odometry pose noise from its covariance (else odom_position_noise, odom_rotation_noise)")
      .add_double("odom_position_noise", d.odom_position_noise, "m", 1e-4, 10.0,
                  "odometry position 1-sigma if its covariance is not used")
      .add_double("odom_rotation_noise", d.odom_rotation_noise, "rad", 1e-5, 1.0,
                  "odometry rotation 1-sigma if its covariance is not used")
      .add_double("odom_position_floor", d.odom_position_floor, "m", 0.0, 1.0,
                  "lower bound of the odometry position 1-sigma when its covariance is used")
      .add_double("odom_rotation_floor", d.odom_rotation_floor, "rad", 0.0, 0.5,
                  "lower bound of the odometry rotation 1-sigma when its covariance is used")
      .add_double("init_velocity_sigma", d.init_velocity_sigma, "m/s", 1e-4, 100.0,
                  "initial velocity uncertainty (the filter starts at rest)")
      .add_double("init_attitude_sigma", d.init_attitude_sigma, "rad", 0.0, 1.0,
                  "initial attitude uncertainty beyond the first pose's own")
      .add_double("init_accel_bias_sigma", d.init_accel_bias_sigma, "m/s^2", 1e-5, 10.0,
                  "initial accelerometer-bias uncertainty")
      .add_double("init_gyro_bias_sigma", d.init_gyro_bias_sigma, "rad/s", 1e-6, 1.0, "initial gyro-bias uncertainty");
  return estimation::add_input_timing(s, d);  // history, timeouts, clock guard, gravity
}

class EskfPlugin final : public estimation::FilterPlugin<eskf::Eskf> {
 public:
  EskfPlugin() : FilterPlugin("eskf") {}

  void configure(const Params& p, Context& ctx) override {
    eskf::EskfConfig c;
    c.accel_noise = p.get_double("accel_noise");
    c.gyro_noise = p.get_double("gyro_noise");
    c.accel_bias_walk = p.get_double("accel_bias_walk");
    c.gyro_bias_walk = p.get_double("gyro_bias_walk");
    c.use_attitude = p.get_bool("use_attitude");
    c.attitude_noise = p.get_double("attitude_noise");
    c.attitude_correlation = p.get_double("attitude_correlation");
    c.use_odometry_covariance = p.get_bool("use_odometry_covariance");
    c.odom_position_noise = p.get_double("odom_position_noise");
    c.odom_rotation_noise = p.get_double("odom_rotation_noise");
    c.odom_position_floor = p.get_double("odom_position_floor");
    c.odom_rotation_floor = p.get_double("odom_rotation_floor");
    c.init_velocity_sigma = p.get_double("init_velocity_sigma");
    c.init_attitude_sigma = p.get_double("init_attitude_sigma");
    c.init_accel_bias_sigma = p.get_double("init_accel_bias_sigma");
    c.init_gyro_bias_sigma = p.get_double("init_gyro_bias_sigma");
    estimation::read_input_timing(p, c);
    set_core(std::make_unique<eskf::Eskf>(c), ctx);  // validates
  }

  Json report() const override {
    if (!core()) return Json::object();
    const auto& c = core()->counters();
    const auto& x = core()->nominal();
    const auto vec = [](const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); };
    return Json{{"imu_accepted", c.imu_accepted},
                {"odometry_accepted", c.odometry_accepted},
                {"imu_rejected", c.imu_rejected},
                {"odometry_rejected", c.odometry_rejected},
                {"late_inputs", c.late_inputs},
                {"reapplied", c.reapplied},
                // Consistency in flight: a mean NIS far above its degrees of freedom (6, 2)
                // says the filter is too confident, far below that it is too cautious.
                {"odometry_nis_mean", c.odometry_nis.mean()},
                {"tilt_nis_mean", c.tilt_nis.mean()},
                {"accel_bias", vec(x.accel_bias)},
                {"gyro_bias", vec(x.gyro_bias)},
                {"last_rejection", core()->last_rejection()}};
  }
};

}  // namespace
}  // namespace kestrel

KESTREL_PLUGIN(estimation, eskf, "1.0.0",
               "Error-state EKF: IMU prediction, LiDAR pose and FC tilt updates, biases -> state at 50 Hz",
               kestrel::EskfPlugin, kestrel::eskf_schema)
