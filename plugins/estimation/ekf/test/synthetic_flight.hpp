#pragma once
// Synthetic data for the estimator tests: a flight like the paper's control
// test (five targets, at most 1 m/s, hovering in between, with a little
// wobble), a realistic IMU (accelerometer white noise and bias random walk,
// fused attitude with a few tenths of a degree of error and its own yaw
// reference) and 10 Hz odometry with 1-2 cm noise that arrives late.
#include <cstdint>
#include <functional>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::ekf::testing {

struct Truth {
  double t = 0.0;
  Vec3 p, v, a;
  Quat q;       // body -> map
  Vec3 omega;   // body rates
};

/// A trajectory with the attitude a multirotor flies it with (thrust axis along a + g).
class Flight {
 public:
  virtual ~Flight() = default;
  Truth at(double t) const;
  virtual double duration() const = 0;

 protected:
  /// Position (derivative 0), velocity (1) or acceleration (2) at t.
  virtual Vec3 pva(double t, int derivative) const = 0;

 private:
  Quat attitude(double t) const;
};

/// The paper's control test: five targets, minimum-jerk legs at <= 1 m/s peak, 4 s holds.
class ControlTestFlight final : public Flight {
 public:
  ControlTestFlight();
  double duration() const override { return duration_; }

 private:
  struct Leg {
    double t0, T;
    Vec3 from, to;
  };
  std::vector<Leg> legs_;
  double duration_ = 0.0;
  Vec3 pva(double t, int derivative) const override;
};

/// Hovering after take-off while bobbing up and down, as a vehicle does whose
/// altitude loop is disturbed: z = altitude - amplitude cos(2 pi t / period), from rest.
class VerticalBobFlight final : public Flight {
 public:
  VerticalBobFlight(double altitude, double amplitude, double period, double duration)
      : altitude_(altitude), amplitude_(amplitude), period_(period), duration_(duration) {}
  double duration() const override { return duration_; }

 private:
  double altitude_, amplitude_, period_, duration_;
  Vec3 pva(double t, int derivative) const override;
};

struct SensorConfig {
  double imu_rate = 50.0;             // Hz
  double accel_density = 0.05;        // m/s^2/sqrt(Hz), white
  double accel_bias_walk = 0.003;     // m/s^2/sqrt(s)
  Vec3 accel_bias0 = Vec3(0.04, -0.03, 0.06);  // m/s^2, body frame
  double attitude_white = 0.1 * M_PI / 180;    // rad per sample
  double attitude_slow = 0.2 * M_PI / 180;     // rad, Gauss-Markov, 5 s correlation
  double imu_yaw_reference = 0.6;     // rad: map_yaw - imu_yaw at t = 0
  double imu_yaw_drift = 0.5 * M_PI / 180 / 60;  // rad/s
  double gyro_noise = 0.005;          // rad/s
  double odom_rate = 10.0;            // Hz
  double odom_phase = 0.005;          // s: scan ends do not line up with IMU stamps
  double odom_sigma = 0.015;          // m
  double odom_rot_sigma = 0.005;      // rad
  double odom_reported_sigma = -1.0;  // m: position 1-sigma the odometry's covariance claims (< 0: odom_sigma)
  double odom_latency = 0.05;         // s: processing time, the odometry arrives this late
  double dropout_start = -1.0, dropout_end = -1.0;  // s: no odometry stamped in [start, end)
  double gravity = 9.81;
  uint64_t seed = 7;
};

/// One input for the filter, in arrival order.
struct Event {
  double arrival = 0.0;
  bool is_imu = true;
  ImuSample imu;
  OdometryEstimate odom;
};

/// All IMU and odometry events of the flight, sorted by arrival time (ties: IMU first).
std::vector<Event> make_events(const Flight& flight, const SensorConfig& s);

}  // namespace kestrel::ekf::testing

namespace kestrel::ekf::testing {

/// One 50 Hz output of the filter next to the truth.
struct Sample {
  double t = 0.0;
  bool valid = false;
  Vec3 p, v, p_true, v_true;
};

/// Feeds the events to the filter (any estimator with add_imu, add_odometry
/// and state) in arrival order ("now" = arrival) and queries state(t) right
/// after every IMU sample, as the executive does at 50 Hz.
template <class Filter>
std::vector<Sample> run_filter(Filter& filter, const Flight& flight, const std::vector<Event>& events) {
  std::vector<Sample> out;
  for (const auto& e : events) {
    if (!e.is_imu) {
      filter.add_odometry(e.odom, e.arrival);
      continue;
    }
    filter.add_imu(e.imu, e.arrival);
    const VehicleState st = filter.state(e.imu.t);
    const Truth tr = flight.at(e.imu.t);
    out.push_back({e.imu.t, st.valid, st.position, st.velocity, tr.p, tr.v});
  }
  return out;
}

/// Root-mean-square velocity error (norm over the three axes) of the valid samples in [t_from, t_to].
double velocity_rmse(const std::vector<Sample>& s, double t_from, double t_to);
/// Per-axis velocity RMSE over [t_from, t_to].
Vec3 velocity_rmse_axes(const std::vector<Sample>& s, double t_from, double t_to);
/// Largest velocity error norm in [t_from, t_to].
double max_velocity_error(const std::vector<Sample>& s, double t_from, double t_to);

}  // namespace kestrel::ekf::testing
