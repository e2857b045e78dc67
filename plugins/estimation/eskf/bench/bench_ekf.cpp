// Cost per input of both estimators at the paper's rates, with a correctness
// check on the state: an on-time IMU sample, a late odometry (50 ms: two to
// three IMU samples re-applied), and a 50 Hz state query. BM_* is the paper's
// EKF, BM_Eskf* the error-state EKF (issue 29: at most 20 us per IMU
// prediction and 50 us per LiDAR update, replay included).
#include <benchmark/benchmark.h>

#include "ekf.hpp"
#include "eskf.hpp"

namespace {

using namespace kestrel;
using namespace kestrel::ekf;

ImuSample imu_at(double t) {
  ImuSample s;
  s.t = t;
  s.specific_force = Vec3(0.01, -0.02, 9.81);
  return s;
}

OdometryEstimate odom_at(double t) {
  OdometryEstimate o;
  o.t = t;
  o.pose.position = Vec3(1, 2, 3);
  return o;
}

void BM_FlightSecond(benchmark::State& st) {
  // One second of flight: 50 IMU samples, 10 odometry poses 50 ms late, 50 state queries.
  Ekf ekf;
  double t0 = 0.0;
  for (auto _ : st) {
    for (int k = 0; k < 50; ++k) {
      const double t = t0 + 0.02 * k;
      ekf.add_imu(imu_at(t), t);
      if (k % 5 == 2) ekf.add_odometry(odom_at(t - 0.045), t);
      benchmark::DoNotOptimize(ekf.state(t));
    }
    t0 += 1.0;
  }
  const auto s = ekf.state(t0);
  if (!s.valid || (s.position - Vec3(1, 2, 3)).norm() > 0.05) st.SkipWithError("estimate drifted off the hover point");
  st.counters["reapplied_per_s"] = benchmark::Counter(static_cast<double>(ekf.counters().reapplied) / (t0 + 1e-9));
}
BENCHMARK(BM_FlightSecond)->Unit(benchmark::kMicrosecond);

void BM_ImuOnTime(benchmark::State& st) {
  Ekf ekf;
  ekf.add_odometry(odom_at(0.0), 0.0);
  double t = 0.0;
  for (auto _ : st) {
    t += 0.02;
    benchmark::DoNotOptimize(ekf.add_imu(imu_at(t), t));
    if (static_cast<long>(t * 50 + 0.5) % 5 == 0) ekf.add_odometry(odom_at(t), t);
  }
}
BENCHMARK(BM_ImuOnTime);

void BM_StateQuery(benchmark::State& st) {
  Ekf ekf;
  for (int k = 0; k <= 100; ++k) {
    ekf.add_imu(imu_at(0.02 * k), 0.02 * k);
    if (k % 5 == 0) ekf.add_odometry(odom_at(0.02 * k), 0.02 * k);
  }
  for (auto _ : st) benchmark::DoNotOptimize(ekf.state(2.01));
}
BENCHMARK(BM_StateQuery);

// ---- the error-state EKF ----

ImuSample fc_imu_at(double t) {
  ImuSample s = imu_at(t);
  s.orientation_std = 0.035;  // a flight controller's attitude, fused as a tilt measurement
  return s;
}

void BM_EskfFlightSecond(benchmark::State& st) {
  eskf::Eskf f;
  double t0 = 0.0;
  for (auto _ : st) {
    for (int k = 0; k < 50; ++k) {
      const double t = t0 + 0.02 * k;
      f.add_imu(fc_imu_at(t), t);
      if (k % 5 == 2) f.add_odometry(odom_at(t - 0.045), t);
      benchmark::DoNotOptimize(f.state(t));
    }
    t0 += 1.0;
  }
  const auto s = f.state(t0);
  if (!s.valid || (s.position - Vec3(1, 2, 3)).norm() > 0.05) st.SkipWithError("estimate drifted off the hover point");
  st.counters["reapplied_per_s"] = benchmark::Counter(static_cast<double>(f.counters().reapplied) / (t0 + 1e-9));
}
BENCHMARK(BM_EskfFlightSecond)->Unit(benchmark::kMicrosecond);

/// One IMU prediction with its tilt update, on time (no replay).
void BM_EskfImuPrediction(benchmark::State& st) {
  eskf::Eskf f;
  f.add_odometry(odom_at(0.0), 0.0);
  double t = 0.0;
  for (auto _ : st) {
    t += 0.02;
    benchmark::DoNotOptimize(f.add_imu(fc_imu_at(t), t));
    if (static_cast<long>(t * 50 + 0.5) % 5 == 0) f.add_odometry(odom_at(t), t);
  }
}
BENCHMARK(BM_EskfImuPrediction);

/// One LiDAR pose update 45 ms late: inserted, and the two or three IMU samples after it re-applied.
void BM_EskfLateLidarUpdate(benchmark::State& st) {
  eskf::Eskf f;
  f.add_odometry(odom_at(0.0), 0.0);
  double t = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    for (int k = 0; k < 5; ++k) {
      t += 0.02;
      f.add_imu(fc_imu_at(t), t);
    }
    st.ResumeTiming();
    benchmark::DoNotOptimize(f.add_odometry(odom_at(t - 0.045), t));
  }
  st.counters["reapplied_per_update"] =
      benchmark::Counter(static_cast<double>(f.counters().reapplied) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_EskfLateLidarUpdate);

void BM_EskfStateQuery(benchmark::State& st) {
  eskf::Eskf f;
  for (int k = 0; k <= 100; ++k) {
    f.add_imu(fc_imu_at(0.02 * k), 0.02 * k);
    if (k % 5 == 0) f.add_odometry(odom_at(0.02 * k), 0.02 * k);
  }
  for (auto _ : st) benchmark::DoNotOptimize(f.state(2.01));
}
BENCHMARK(BM_EskfStateQuery);

}  // namespace

BENCHMARK_MAIN();
