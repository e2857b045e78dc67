// The estimator fed by the simulator's IMU model (kestrel::sim::ImuModel:
// white noise, bias random walk, correlated attitude error, yaw drift) on the
// control-test flight, with 10 Hz odometry (1.5 cm) arriving 50 ms late.
// Set KESTREL_EKF_CSV=<file> to write t, estimated and true velocity per axis
// for the paper-style velocity plot (tools/plot_velocity.py).
#include <gtest/gtest.h>

#include <cstdlib>
#include <deque>
#include <fstream>
#include <random>

#include "ekf.hpp"
#include "kestrel/sim/imu.hpp"
#include "kestrel/sim/simulator.hpp"
#include "sim_imu_events.hpp"

namespace kestrel::ekf {
namespace {

using testing::ControlTestFlight;

std::vector<testing::Sample> fly(const sim::ImuConfig& imu, const testing::SensorConfig& s, uint64_t seed) {
  const ControlTestFlight flight;
  Ekf ekf;
  return testing::run_filter(ekf, flight, testing::sim_imu_events(flight, imu, s, seed));
}

TEST(EkfWithSimImu, VelocityRmseOnTheControlTestFlight) {
  const ControlTestFlight flight;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const auto r = fly(sim::ImuConfig{}, testing::SensorConfig{}, seed);
    const Vec3 axes = testing::velocity_rmse_axes(r, 0.5, flight.duration());
    const double norm = testing::velocity_rmse(r, 0.5, flight.duration());
    std::printf("sim IMU, seed %lu: velocity RMSE x %.4f y %.4f z %.4f, norm %.4f m/s\n",
                static_cast<unsigned long>(seed), axes.x(), axes.y(), axes.z(), norm);
    EXPECT_LE(norm, 0.05) << "seed " << seed;
    if (const char* path = std::getenv("KESTREL_EKF_CSV"); path != nullptr && seed == 1) {
      std::ofstream csv(path);
      csv << "t,vx,vy,vz,vx_true,vy_true,vz_true\n";
      for (const auto& x : r)
        csv << x.t << ',' << x.v.x() << ',' << x.v.y() << ',' << x.v.z() << ',' << x.v_true.x() << ','
            << x.v_true.y() << ',' << x.v_true.z() << '\n';
    }
  }
}

TEST(EkfWithSimImu, NoisierImuStillMeetsThePerAxisBound) {
  sim::ImuConfig noisy;
  noisy.accel_noise_density = 0.05;
  noisy.attitude_noise = 0.3 * M_PI / 180;
  const ControlTestFlight flight;
  const auto r = fly(noisy, testing::SensorConfig{}, 4);
  const Vec3 axes = testing::velocity_rmse_axes(r, 0.5, flight.duration());
  std::printf("sim IMU 0.05 m/s^2/sqrt(Hz), 0.3 deg: velocity RMSE x %.4f y %.4f z %.4f m/s\n", axes.x(), axes.y(),
              axes.z());
  EXPECT_LE(axes.maxCoeff(), 0.05);
}

TEST(EkfWithSimImu, OneSecondOdometryDropout) {
  testing::SensorConfig s;
  s.dropout_start = 12.0;
  s.dropout_end = 13.0;
  const auto nominal = fly(sim::ImuConfig{}, testing::SensorConfig{}, 5);
  const auto dropped = fly(sim::ImuConfig{}, s, 5);
  const double back = s.dropout_end + s.odom_latency;
  const double during = testing::max_velocity_error(dropped, s.dropout_start, back);
  std::printf("sim IMU dropout: max velocity error during the 1 s gap %.3f m/s\n", during);
  EXPECT_LT(during, 0.3);
  ASSERT_EQ(nominal.size(), dropped.size());
  double worst_after = 0.0;
  for (size_t i = 0; i < dropped.size(); ++i)
    if (dropped[i].t >= back + 1.0 && dropped[i].t <= back + 5.0)
      worst_after = std::max(worst_after, (dropped[i].v - nominal[i].v).norm());
  std::printf("sim IMU dropout: 1-5 s after the return, largest difference to the undisturbed run %.4f m/s\n",
              worst_after);
  EXPECT_LT(worst_after, 0.03);
}

TEST(EkfWithSimImu, InTheSimulatorsControlTestWorld) {
  // The whole simulator (kinematic mode over the paper's control-test world):
  // its IMU at its own instants and its truth, odometry = truth + 1.5 cm noise, 50 ms late.
  const ControlTestFlight flight;
  sim::SimConfig cfg;
  cfg.seed = 11;
  sim::Simulator simulator(sim::World::load(KESTREL_SOURCE_DIR "/configs/worlds/control_test.yaml"), cfg);
  simulator.set_kinematic([&flight](double t) {
    const testing::Truth tr = flight.at(t);
    Pose p;
    p.position = tr.p;
    p.orientation = tr.q;
    return p;
  });
  Ekf ekf;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.015);
  std::deque<OdometryEstimate> in_flight;  // computed, not yet delivered
  double err2 = 0.0;
  long n = 0;
  for (int k = 1; k * 0.02 <= flight.duration(); ++k) {
    const double t_end = k * 0.02;
    simulator.advance(t_end, {}, [&](const ImuSample& imu) { ekf.add_imu(imu, t_end); });
    if (k % 5 == 0) {
      OdometryEstimate o;
      o.t = t_end;
      const TruthState tr = simulator.truth_at(t_end);
      o.pose.position = tr.pose.position + Vec3(noise(rng), noise(rng), noise(rng));
      o.pose.orientation = tr.pose.orientation;
      o.covariance = Mat6::Identity() * 0.015 * 0.015;
      in_flight.push_back(o);
    }
    while (!in_flight.empty() && in_flight.front().t + 0.05 <= t_end + 1e-9) {
      ASSERT_TRUE(ekf.add_odometry(in_flight.front(), t_end).accepted);
      in_flight.pop_front();
    }
    const VehicleState s = ekf.state(t_end);
    if (!s.valid || t_end < 0.5) continue;
    err2 += (s.velocity - simulator.truth_at(t_end).velocity).squaredNorm();
    ++n;
  }
  const double rmse = std::sqrt(err2 / n);
  std::printf("simulator (control_test world, kinematic): velocity RMSE %.4f m/s over %ld states\n", rmse, n);
  EXPECT_LE(rmse, 0.05);
  EXPECT_EQ(ekf.health(flight.duration()).rejected, 0);
  EXPECT_GT(ekf.counters().late_inputs, 400);
}

}  // namespace
}  // namespace kestrel::ekf
