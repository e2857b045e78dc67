// The `sim` hardware plugin: libkestrel_sim behind the Hardware slot. Reads
// the world from the config's `world:` entry and the seed from the run.
#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>

#include "fc_failsafe.hpp"
#include "kestrel/plugin.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel/sim/world_io.hpp"
#include "kestrel/slots/hardware.hpp"
#include "kestrel/portable_random.hpp"

namespace {

using namespace kestrel;
using kestrel::sim::SimConfig;


std::vector<double> values(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

ParamSchema sim_schema() {
  const SimConfig d;
  const sim::RigidBodyConfig& rb = d.rigid_body;
  ParamSchema s;
  // LiDAR (Ouster OS0-128 defaults).
  s.add_int("lidar_rings", d.lidar.rings, "", 1, 512, "LiDAR beams (rings), evenly spread over the vertical field of view")
      .add_int("lidar_columns", d.lidar.columns, "", 64, 4096, "azimuth columns per sweep (OS0: 512, 1024 or 2048)")
      .add_double("lidar_rate", d.lidar.rate_hz, "Hz", 1, 50, "sweeps per second")
      .add_double("lidar_fov_down", d.lidar.fov_down, "rad", -M_PI / 2, 0, "elevation of the lowest ring")
      .add_double("lidar_fov_up", d.lidar.fov_up, "rad", 0, M_PI / 2, "elevation of the highest ring")
      .add_double("lidar_min_range", d.lidar.min_range, "m", 0, 5, "returns closer than this are dropped")
      .add_double("lidar_max_range", d.lidar.max_range, "m", 1, 300, "no returns beyond this range")
      .add_double("lidar_range_noise", d.lidar.range_noise, "m", 0, 1, "1-sigma Gaussian range noise")
      .add_double("lidar_dropout", d.lidar.dropout, "", 0, 0.9, "probability that a return is lost")
      .add_double("lidar_grazing_cos", d.lidar.grazing_cos, "", 0, 0.99,
                  "below this |cos(incidence)| returns fade out linearly (grazing loss)")
      .add_vector("lidar_mount_xyz", {0.05, 0.0, -0.15}, "m", 3, -2, 2, "LiDAR position in base_link")
      .add_vector("lidar_mount_rpy", {0, 0, 0}, "rad", 3, -M_PI, M_PI, "LiDAR roll, pitch, yaw in base_link")
      .add_bool("lidar_mask_body", d.lidar.mask_body, "beams blocked by the airframe return nothing")
      // The artefacts of a real sensor (issue 23); defaults: the ideal sensor, docs give an OS0-128's values.
      .add_enum("lidar_airframe", "body", {"body", "m210"},
                "the airframe around the LiDAR: its central body, or the M210's body, arms, props and legs")
      .add_bool("lidar_airframe_returns", d.lidar.airframe_returns,
                "beams blocked by the airframe return its range (a real sensor sees its props and legs)")
      .add_double("lidar_range_noise_per_m", d.lidar.range_noise_per_m, "m/m", 0, 0.01,
                  "growth of the range noise's 1-sigma with range (OS0: 0.0005)")
      .add_double("lidar_beam_divergence", d.lidar.beam_divergence, "rad", 0, 0.05,
                  "beam full angle: its footprint spreads the range on oblique surfaces (OS0: 0.0061)")
      .add_double("lidar_mixed_pixel_prob", d.lidar.mixed_pixel_prob, "", 0, 1,
                  "probability that a beam at a depth edge returns in between (OS0: 0.5)")
      .add_double("lidar_mixed_pixel_edge", d.lidar.mixed_pixel_edge, "m", 0.01, 10,
                  "range jump to a neighbouring beam that counts as a depth edge")
      .add_double("lidar_detection_range", d.lidar.detection_range, "m", 0, 500,
                  "range detected half the time at reflectivity 1, normal incidence; 0: off (OS0: 55)")
      .add_double("lidar_reflectivity", d.lidar.reflectivity, "", 0.01, 1, "reflectivity of every surface")
      .add_double("lidar_calibration_error", d.lidar.calibration_error, "rad", 0, 0.05,
                  "1-sigma per-beam elevation and azimuth offsets, drawn per seed (OS0 as shipped: 0.0005)")
      .add_double("lidar_stamp_jitter", d.lidar.stamp_jitter, "s", 0, 0.04,
                  "1-sigma error of each sweep's time stamp (host stamping: 0.002)")
      .add_double("lidar_packet_loss", d.lidar.packet_loss, "", 0, 0.5,
                  "probability that a 16-column packet is lost (its columns have no points)")
      .add_double("lidar_sweep_loss", d.lidar.sweep_loss, "", 0, 0.5, "probability that a whole sweep is lost")
      .add_double("lidar_extrinsic_error_m", 0.0, "m", 0, 0.2,
                  "offset of the mount handed to the plugins from the true one, in a direction drawn per seed")
      .add_double("lidar_extrinsic_error_rad", 0.0, "rad", 0, 0.2,
                  "rotation of the mount handed to the plugins from the true one, about an axis drawn per seed")
      // IMU / flight controller.
      .add_double("imu_rate", d.imu.rate_hz, "Hz", 10, 1000, "IMU and fused-attitude samples per second")
      .add_double("imu_accel_noise", d.imu.accel_noise_density, "m/s^2/sqrt(Hz)", 0, 1, "accelerometer white-noise density")
      .add_double("imu_accel_bias_walk", d.imu.accel_bias_walk, "m/s^3/sqrt(Hz)", 0, 1, "accelerometer bias random walk")
      .add_double("imu_gyro_noise", d.imu.gyro_noise_density, "rad/s/sqrt(Hz)", 0, 1, "gyro white-noise density")
      .add_double("imu_gyro_bias_walk", d.imu.gyro_bias_walk, "rad/s^2/sqrt(Hz)", 0, 1, "gyro bias random walk")
      .add_double("imu_accel_bias", d.imu.accel_bias_initial, "m/s^2", 0, 2,
                  "1-sigma per axis of the accelerometer bias at power-on")
      .add_double("imu_gyro_bias", d.imu.gyro_bias_initial, "rad/s", 0, 0.2, "1-sigma per axis of the gyro bias at power-on")
      .add_double("imu_attitude_noise", d.imu.attitude_noise, "rad", 0, 0.2,
                  "1-sigma error of the fused attitude (reported with every sample as its accuracy)")
      .add_double("imu_attitude_tau", d.imu.attitude_noise_tau, "s", 0.01, 60,
                  "correlation time of the fused attitude's error (a filter's error, not white)")
      .add_enum("imu_attitude_source", "noise", {"noise", "filter"},
                "fused attitude: the truth times a correlated error (noise), or a flight controller's "
                "complementary filter on the simulated gyro and accelerometer (filter)")
      .add_double("imu_filter_kp", d.imu.attitude_filter.kp, "1/s", 0, 10,
                  "filter source: accelerometer correction gain (tilt follows a sustained acceleration in 1/kp s)")
      .add_double("imu_filter_ki", d.imu.attitude_filter.ki, "1/s^2", 0, 1, "filter source: gyro-bias integral gain")
      .add_double("imu_vibration_accel", d.imu.vibration_accel, "m/s^2", 0, 20,
                  "RMS per axis of the frame's vibration on the accelerometer, at the rotor frequency")
      .add_double("imu_vibration_gyro", d.imu.vibration_gyro, "rad/s", 0, 2,
                  "RMS per axis of the frame's vibration on the gyro")
      .add_double("imu_vibration_hz", d.imu.vibration_hz, "Hz", 1, 1000,
                  "rotor frequency of the vibration (aliased by the IMU's output rate)")
      .add_double("imu_yaw_drift", d.imu.yaw_drift_walk, "rad/sqrt(s)", 0, 0.1, "random walk of the fused yaw")
      // Dynamics of a DJI Matrice 210 v2-class vehicle, mass-normalised.
      .add_double("attitude_tau", d.mav.attitude_tau, "s", 0.02, 2, "roll/pitch first-order lag")
      .add_double("yaw_rate_tau", d.mav.yaw_rate_tau, "s", 0.01, 2, "yaw-rate first-order lag")
      .add_double("climb_tau", d.mav.climb_tau, "s", 0.02, 3, "climb-rate first-order lag")
      .add_double("max_tilt", d.mav.max_tilt, "rad", 0.05, 1.2, "tilt limit of the attitude controller")
      .add_double("max_yaw_rate", d.mav.max_yaw_rate, "rad/s", 0.1, 6, "yaw-rate limit")
      .add_double("max_climb", d.mav.max_climb, "m/s", 0.1, 10, "climb-rate limit")
      .add_double("max_descent", d.mav.max_descent, "m/s", 0.1, 10, "descent-rate limit")
      .add_double("max_thrust", d.mav.max_thrust, "m/s^2", 10, 60, "thrust limit per unit mass")
      .add_double("drag_linear", d.mav.drag_linear, "1/s", 0, 2, "linear (rotor) drag on air-relative velocity")
      .add_double("drag_quadratic", d.mav.drag_quadratic, "1/m", 0, 1, "quadratic (body) drag on air-relative velocity")
      .add_double("gear_height", d.mav.gear_height, "m", 0, 1, "base_link height above ground when landed")
      .add_double("physics_rate", d.physics_rate_hz, "Hz", 200, 5000, "RK4 integration steps per second")
      // The rigid-body model (issue 23): a plant that is not the MPC's first-order model.
      .add_enum("dynamics", "lagged", {"lagged", "rigid_body"},
                "vehicle model: first-order lags as the DJI low-level controller presents the vehicle (lagged), or "
                "a 6-DoF rigid body with four rotors and an onboard PX4-style attitude controller (rigid_body; "
                "the rigid_* parameters, with the limits, drag and gear above)")
      .add_double("rigid_mass", rb.mass, "kg", 0.5, 20, "rigid_body: take-off mass (M210 v2 with two TB55: 4.8)")
      .add_vector("rigid_inertia", values(rb.inertia), "kg m^2", 3, 1e-3, 5,
                  "rigid_body: principal moments of inertia about body x, y, z")
      .add_double("rigid_arm_length", rb.arm_length, "m", 0.05, 2, "rigid_body: hub to rotor axis (M210: 643 mm wheelbase)")
      .add_double("rigid_rotor_max_thrust", rb.rotor_max_thrust, "N", 0.5, 200,
                  "rigid_body: thrust of one rotor at rigid_rotor_max_speed (thrust k_f w^2)")
      .add_double("rigid_rotor_max_speed", rb.rotor_max_speed, "rad/s", 50, 5000, "rigid_body: rotor speed limit")
      .add_double("rigid_rotor_idle_speed", rb.rotor_idle_speed, "rad/s", 0, 2000,
                  "rigid_body: the slowest an armed rotor turns (the mixer's lower limit)")
      .add_double("rigid_torque_ratio", rb.torque_ratio, "m", 0.001, 0.1,
                  "rigid_body: rotor reaction torque per newton of thrust (k_m / k_f)")
      .add_double("rigid_motor_tau", rb.motor_tau, "s", 0.005, 0.3, "rigid_body: first-order lag of each rotor's speed")
      .add_double("rigid_fc_rate", rb.fc_rate, "Hz", 50, 2000,
                  "rigid_body: flight controller loop rate (the physics is sub-stepped to at least this)")
      .add_vector("rigid_attitude_p", values(rb.attitude_p), "1/s", 3, 0, 50,
                  "rigid_body: attitude error to body-rate setpoint, roll, pitch, yaw (PX4 MC_*_P)")
      .add_vector("rigid_rate_p", values(rb.rate_p), "1/s", 3, 0, 200,
                  "rigid_body: body-rate error to angular acceleration")
      .add_vector("rigid_rate_i", values(rb.rate_i), "1/s^2", 3, 0, 500, "rigid_body: body-rate integral gain")
      .add_vector("rigid_rate_d", values(rb.rate_d), "", 3, 0, 5,
                  "rigid_body: measured angular acceleration fed back (the rate loop's D, low-passed at 30 Hz)")
      .add_vector("rigid_max_rate", values(rb.max_rate), "rad/s", 3, 0.1, 20, "rigid_body: body-rate setpoint limits")
      .add_double("rigid_climb_p", rb.climb_p, "1/s", 0.1, 50,
                  "rigid_body: climb-rate error to vertical acceleration (PX4 MPC_Z_VEL_P_ACC)")
      .add_double("rigid_climb_i", rb.climb_i, "1/s^2", 0, 50, "rigid_body: climb-rate integral gain (PX4 MPC_Z_VEL_I_ACC)")
      .add_double("rigid_hover_thrust_error", rb.hover_thrust_error, "", -0.45, 0.45,
                  "rigid_body: the controller's hover-thrust estimate is off by this fraction (its integrator takes it out)")
      // Wind.
      .add_vector("wind_mean", {0, 0, 0}, "m/s", 3, -20, 20, "mean wind in map")
      .add_double("wind_gust_sigma", d.wind.gust_sigma, "m/s", 0, 10, "1-sigma horizontal gust speed")
      .add_double("wind_gust_tau", d.wind.gust_tau, "s", 0.1, 60, "gust correlation time")
      // GNSS: the slot has no GNSS channel yet, so fixes go to a file.
      .add_bool("gnss_enabled", d.gnss.enabled, "simulate GNSS fixes (written to gnss_log)")
      .add_double("gnss_rate", d.gnss.rate_hz, "Hz", 0.1, 50, "GNSS fixes per second")
      .add_double("gnss_sigma_open", d.gnss.sigma_open, "m", 0, 20, "horizontal 1-sigma error under open sky")
      .add_double("gnss_sigma_blocked", d.gnss.sigma_blocked, "m", 0, 100, "extra error in proportion to the blocked sky")
      .add_double("gnss_min_sky", d.gnss.min_sky, "", 0, 1, "visible sky fraction below which there is no fix")
      .add_string("gnss_log", "", "file for the fixes, one 't x y z sigma sky' line each (relative to the config)")
      // Ground truth.
      .add_double("body_radius", d.body_radius, "m", 0.05, 3, "collision sphere of the vehicle about base_link")
      .add_double("truth_history", d.history, "s", 1, 120, "seconds of truth kept for truth_at()")
      .add_bool("crash_on_collision", true,
                "a collision ends the flight, as it would the real vehicle's (false: it flies on through, to see "
                "what the pipeline does next)");
  return s;
}

Vec3 vec3(const Params& p, const char* key) {
  const auto& v = p.get_vector(key);
  if (v.size() != 3) throw std::invalid_argument(std::string("sim: ") + key + " needs 3 values");
  return Vec3(v[0], v[1], v[2]);
}

SimConfig to_config(const Params& p, uint64_t seed) {
  SimConfig c;
  c.lidar.rings = int(p.get_int("lidar_rings"));
  c.lidar.columns = int(p.get_int("lidar_columns"));
  c.lidar.rate_hz = p.get_double("lidar_rate");
  c.lidar.fov_down = p.get_double("lidar_fov_down");
  c.lidar.fov_up = p.get_double("lidar_fov_up");
  c.lidar.min_range = p.get_double("lidar_min_range");
  c.lidar.max_range = p.get_double("lidar_max_range");
  c.lidar.range_noise = p.get_double("lidar_range_noise");
  c.lidar.dropout = p.get_double("lidar_dropout");
  c.lidar.grazing_cos = p.get_double("lidar_grazing_cos");
  const Vec3 rpy = vec3(p, "lidar_mount_rpy");
  c.lidar.extrinsic = Iso3::Identity();
  c.lidar.extrinsic.translation() = vec3(p, "lidar_mount_xyz");
  c.lidar.extrinsic.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                                Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                                   .toRotationMatrix();
  c.lidar.mask_body = p.get_bool("lidar_mask_body");
  if (p.get_string("lidar_airframe") == "m210") c.lidar.airframe_parts = sim::airframe_m210();
  c.lidar.airframe_returns = p.get_bool("lidar_airframe_returns");
  c.lidar.range_noise_per_m = p.get_double("lidar_range_noise_per_m");
  c.lidar.beam_divergence = p.get_double("lidar_beam_divergence");
  c.lidar.mixed_pixel_prob = p.get_double("lidar_mixed_pixel_prob");
  c.lidar.mixed_pixel_edge = p.get_double("lidar_mixed_pixel_edge");
  c.lidar.detection_range = p.get_double("lidar_detection_range");
  c.lidar.reflectivity = p.get_double("lidar_reflectivity");
  c.lidar.calibration_error = p.get_double("lidar_calibration_error");
  c.lidar.calibration_seed = seed;  // one sensor per run
  c.lidar.stamp_jitter = p.get_double("lidar_stamp_jitter");
  c.lidar.packet_loss = p.get_double("lidar_packet_loss");
  c.lidar.sweep_loss = p.get_double("lidar_sweep_loss");
  c.imu.rate_hz = p.get_double("imu_rate");
  c.imu.accel_noise_density = p.get_double("imu_accel_noise");
  c.imu.accel_bias_walk = p.get_double("imu_accel_bias_walk");
  c.imu.gyro_noise_density = p.get_double("imu_gyro_noise");
  c.imu.gyro_bias_walk = p.get_double("imu_gyro_bias_walk");
  c.imu.accel_bias_initial = p.get_double("imu_accel_bias");
  c.imu.gyro_bias_initial = p.get_double("imu_gyro_bias");
  c.imu.attitude_noise = p.get_double("imu_attitude_noise");
  c.imu.attitude_noise_tau = p.get_double("imu_attitude_tau");
  c.imu.attitude_source =
      p.get_string("imu_attitude_source") == "filter" ? sim::AttitudeSource::Filter : sim::AttitudeSource::Noise;
  c.imu.attitude_filter.kp = p.get_double("imu_filter_kp");
  c.imu.attitude_filter.ki = p.get_double("imu_filter_ki");
  c.imu.vibration_accel = p.get_double("imu_vibration_accel");
  c.imu.vibration_gyro = p.get_double("imu_vibration_gyro");
  c.imu.vibration_hz = p.get_double("imu_vibration_hz");
  c.imu.yaw_drift_walk = p.get_double("imu_yaw_drift");
  c.mav.attitude_tau = p.get_double("attitude_tau");
  c.mav.yaw_rate_tau = p.get_double("yaw_rate_tau");
  c.mav.climb_tau = p.get_double("climb_tau");
  c.mav.max_tilt = p.get_double("max_tilt");
  c.mav.max_yaw_rate = p.get_double("max_yaw_rate");
  c.mav.max_climb = p.get_double("max_climb");
  c.mav.max_descent = p.get_double("max_descent");
  c.mav.max_thrust = p.get_double("max_thrust");
  c.mav.drag_linear = p.get_double("drag_linear");
  c.mav.drag_quadratic = p.get_double("drag_quadratic");
  c.mav.gear_height = p.get_double("gear_height");
  c.physics_rate_hz = p.get_double("physics_rate");
  c.dynamics = p.get_string("dynamics") == "rigid_body" ? sim::DynamicsModel::RigidBody : sim::DynamicsModel::Lagged;
  sim::RigidBodyConfig& rb = c.rigid_body;
  rb.mass = p.get_double("rigid_mass");
  rb.inertia = vec3(p, "rigid_inertia");
  rb.arm_length = p.get_double("rigid_arm_length");
  rb.rotor_max_thrust = p.get_double("rigid_rotor_max_thrust");
  rb.rotor_max_speed = p.get_double("rigid_rotor_max_speed");
  rb.rotor_idle_speed = p.get_double("rigid_rotor_idle_speed");
  rb.torque_ratio = p.get_double("rigid_torque_ratio");
  rb.motor_tau = p.get_double("rigid_motor_tau");
  rb.fc_rate = p.get_double("rigid_fc_rate");
  rb.attitude_p = vec3(p, "rigid_attitude_p");
  rb.rate_p = vec3(p, "rigid_rate_p");
  rb.rate_i = vec3(p, "rigid_rate_i");
  rb.rate_d = vec3(p, "rigid_rate_d");
  rb.max_rate = vec3(p, "rigid_max_rate");
  rb.climb_p = p.get_double("rigid_climb_p");
  rb.climb_i = p.get_double("rigid_climb_i");
  rb.hover_thrust_error = p.get_double("rigid_hover_thrust_error");
  c.wind.mean = vec3(p, "wind_mean");
  c.wind.gust_sigma = p.get_double("wind_gust_sigma");
  c.wind.gust_tau = p.get_double("wind_gust_tau");
  c.gnss.enabled = p.get_bool("gnss_enabled");
  c.gnss.rate_hz = p.get_double("gnss_rate");
  c.gnss.sigma_open = p.get_double("gnss_sigma_open");
  c.gnss.sigma_blocked = p.get_double("gnss_sigma_blocked");
  c.gnss.min_sky = p.get_double("gnss_min_sky");
  c.body_radius = p.get_double("body_radius");
  c.history = p.get_double("truth_history");
  c.seed = seed;
  return c;
}

/// The mount as measured by hand: `truth` moved by `metres` and turned by `radians`,
/// along and about directions drawn from the seed (the same run, the same error).
Iso3 mount_error(const Iso3& truth, double metres, double radians, uint64_t seed) {
  if (metres == 0.0 && radians == 0.0) return truth;
  sim::Rng rng(seed ^ 0x3C6EF372FE94F82Bull);
  PortableNormal n(0.0, 1.0);
  Vec3 shift(n(rng), n(rng), n(rng)), axis(n(rng), n(rng), n(rng));
  Iso3 reported = truth;
  reported.translation() += metres * shift.normalized();
  reported.linear() = truth.linear() * Eigen::AngleAxisd(radians, axis.normalized()).toRotationMatrix();
  return reported;
}

class SimHardware : public Hardware {
 public:
  void configure(const Params& params, Context& ctx) override {
    const std::string world_file = ctx.world_file();
    if (world_file.empty())
      throw std::invalid_argument("sim hardware: the config has no `world:` entry (e.g. world: ../worlds/indoor_gate.yaml)");
    world_ = sim::World::load(world_file);  // WorldFileError names the file and line
    config_ = to_config(params, ctx.seed());
    reported_extrinsic_ = mount_error(config_.lidar.extrinsic, params.get_double("lidar_extrinsic_error_m"),
                                      params.get_double("lidar_extrinsic_error_rad"), ctx.seed());
    crash_on_collision_ = params.get_bool("crash_on_collision");
    sim_ = std::make_unique<sim::Simulator>(world_, config_);
    initial_ = sim_->truth().pose;
    const std::string& log = params.get_string("gnss_log");
    if (config_.gnss.enabled) {
      if (log.empty()) throw std::invalid_argument("sim hardware: gnss_enabled needs gnss_log (a file for the fixes)");
      gnss_out_.open(ctx.resolve_path(log));
      if (!gnss_out_) throw std::invalid_argument("sim hardware: cannot write gnss_log '" + ctx.resolve_path(log) + "'");
      gnss_out_.precision(10);
    }
    ctx.log(LogLevel::Info, "sim: world '" + world_->name() + "' (" + std::to_string(world_->triangle_count()) +
                                " triangles, " + std::to_string(world_->spec().actors.size()) + " actors), seed " +
                                std::to_string(ctx.seed()));
  }

  void advance(double t_end, SensorSink& sink) override {
    if (!sim_) throw std::logic_error("sim hardware: advance() before configure()");
    if (failsafe_requested_.load(std::memory_order_acquire)) fly_failsafe();
    sim_->advance(
        t_end,
        [&](ScanPtr s) {
          ++scans_;
          points_ += s->points.size();
          sink.on_scan(std::move(s));
        },
        [&](const ImuSample& m) {
          ++imu_;
          sink.on_imu(m);
        },
        [&](const sim::GnssFix& f) {
          ++gnss_;
          gnss_out_ << f.t << ' ' << f.position.x() << ' ' << f.position.y() << ' ' << f.position.z() << ' ' << f.sigma
                    << ' ' << f.sky << '\n';
        },
        [&](const ScanProgress& p) { sink.on_scan_progress(p); });
  }

  void deactivate() override {
    if (gnss_out_.is_open()) gnss_out_.flush();
  }

  void command(const AttitudeCommand& cmd) override {
    if (!sim_) throw std::logic_error("sim hardware: command() before configure()");
    if (failsafe_requested_.load(std::memory_order_acquire)) return;  // the flight controller has taken over
    sim_->command(cmd);
  }

  // From the executive's watchdog thread: only the flag crosses threads; the
  // flight controller takes over at the next advance(), on the loop's thread
  // (while the loop is stuck no simulated time passes).
  bool failsafe(const std::string& /*why*/) override {
    failsafe_requested_.store(true, std::memory_order_release);
    return true;
  }

  // What the plugins are told: the true mount only with lidar_extrinsic_error_* at 0.
  Iso3 lidar_extrinsic() const override { return reported_extrinsic_; }
  const GroundTruthSource* ground_truth() const override { return sim_.get(); }
  /// The vehicle hit something: the flight is over.
  bool finished() const override { return crash_on_collision_ && sim_ && sim_->collisions() > 0; }
  /// base_link resting on its gear at the world's start: the map frame's anchor.
  Pose initial_pose() const override { return initial_; }

  Json report() const override {
    Json j = Json::object();
    if (!sim_) return j;
    j["world"] = world_->name();
    j["scans"] = scans_;
    j["imu_samples"] = imu_;
    if (config_.gnss.enabled) j["gnss_fixes"] = gnss_;
    j["mean_points_per_scan"] = scans_ ? double(points_) / double(scans_) : 0.0;
    j["collisions"] = sim_->collisions();
    Json events = Json::array();
    for (const auto& e : sim_->collision_events())
      events.push_back({{"t", e.t}, {"position", {e.position.x(), e.position.y(), e.position.z()}}, {"actor", e.with_actor}});
    j["collision_events"] = events;
    j["min_clearance"] = std::isfinite(sim_->min_clearance()) ? sim_->min_clearance() : -1.0;
    j["rejected_commands"] = sim_->rejected_commands();
    return j;
  }

 private:
  sim::WorldPtr world_;
  SimConfig config_;
  Iso3 reported_extrinsic_ = Iso3::Identity();  // the mount the plugins are told
  std::unique_ptr<sim::Simulator> sim_;
  Pose initial_;
  std::ofstream gnss_out_;
  uint64_t scans_ = 0, imu_ = 0, points_ = 0, gnss_ = 0;
  bool crash_on_collision_ = true;
  std::atomic<bool> failsafe_requested_{false};
  double failsafe_since_ = -1;  // simulated time the flight controller took over
  simhw::FcFailsafe fc_failsafe_;

  void fly_failsafe() {
    if (failsafe_since_ < 0) failsafe_since_ = sim_->time();
    const Vec3 p = sim_->truth().pose.position;
    sim_->command(fc_failsafe_.command(sim_->time() - failsafe_since_, p.z() - world_->ground_height(p.x(), p.y()),
                                       config_.mav.gear_height));
  }
};

}  // namespace

KESTREL_PLUGIN(hardware, sim, "1.0.0", "Simulated M210-class MAV with OS0-128 LiDAR, IMU and ground truth", SimHardware,
               sim_schema)
