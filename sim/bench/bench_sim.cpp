// bench_sim: one full 128 x 1024 sweep in each paper world, with the ideal
// sensor and with every artefact of a real one (target <= 5 ms with them) and one simulated second (10 scans, 50 IMU samples,
// 400 RK4 steps; target well under 0.1 s). Each benchmark also reports what
// it produced (points per scan, samples), so a fast-but-empty run shows.
//   bench_sim --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "kestrel/sim/sim.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

const char* const kWorlds[] = {"control_test", "outdoor_passage", "indoor_gate"};

WorldPtr paper_world(int i) {
  static WorldPtr cache[3];
  if (!cache[i]) cache[i] = World::load(std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/" + kWorlds[i] + ".yaml");
  return cache[i];
}

/// Flying through the world at 1 m/s, 2 m up, from the start towards +x
/// (in indoor_gate that is into the hall through the gate).
Iso3 flying_pose(const World& w, double t) {
  Pose p = w.start();
  p.position += Vec3(t, 0, 2.0);
  return p.iso() * LidarConfig{}.extrinsic;
}

/// Every artefact of a real sensor on (issue 23), at an Ouster OS0-128's values.
LidarConfig os0_with_artefacts() {
  LidarConfig c;
  c.airframe_parts = airframe_m210();
  c.airframe_returns = true;
  c.range_noise_per_m = 0.0005;
  c.beam_divergence = 0.0061;
  c.mixed_pixel_prob = 0.5;
  c.detection_range = 55.0;
  c.calibration_error = 0.0005;
  c.stamp_jitter = 0.002;
  c.packet_loss = 0.001;
  return c;
}

/// range(0): the world; range(1): 0 the ideal sensor, 1 with every artefact.
void BM_Scan(benchmark::State& state) {
  const WorldPtr w = paper_world(int(state.range(0)));
  const LidarModel lidar{state.range(1) ? os0_with_artefacts() : LidarConfig{}};
  Rng rng(1);
  double t = 5.0;  // metres into the flight
  size_t points = 0, scans = 0;
  for (auto _ : state) {
    Scan s = lidar.sweep(*w, [&](double tt) { return flying_pose(*w, tt); }, t, rng, scans);
    points += s.points.size();
    ++scans;
    benchmark::DoNotOptimize(s.points.data());
  }
  state.SetLabel(std::string(kWorlds[state.range(0)]) + (state.range(1) ? " artefacts" : " ideal"));
  state.counters["points"] = double(points) / double(scans);
  state.counters["rays"] = 128.0 * 1024.0;
}
BENCHMARK(BM_Scan)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_SimulatedSecond(benchmark::State& state) {
  const WorldPtr w = paper_world(int(state.range(0)));
  SimConfig cfg;
  cfg.wind.gust_sigma = 0.5;
  Simulator sim(w, cfg);
  AttitudeCommand c;
  c.climb_rate = 1.0;
  sim.command(c);
  sim.advance(2.0, {}, {});  // airborne
  c.climb_rate = 0.0;
  c.pitch = 0.03;
  sim.command(c);
  size_t scans = 0, imu = 0, points = 0;
  const uint64_t steps0 = sim.physics_steps();
  double t = sim.time();
  for (auto _ : state) {
    t += 1.0;
    sim.advance(t, [&](ScanPtr s) { ++scans, points += s->points.size(); }, [&](const ImuSample&) { ++imu; });
  }
  state.SetLabel(kWorlds[state.range(0)]);
  state.counters["scans_per_s"] = double(scans) / double(state.iterations());
  state.counters["imu_per_s"] = double(imu) / double(state.iterations());
  state.counters["steps_per_s"] = double(sim.physics_steps() - steps0) / double(state.iterations());
  state.counters["points"] = double(points) / double(std::max<size_t>(scans, 1));
}
BENCHMARK(BM_SimulatedSecond)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_Distance(benchmark::State& state) {
  const WorldPtr w = paper_world(2);
  Vec3 p(-5, 10, 2);
  double sum = 0;
  for (auto _ : state) {
    p.x() += 0.01;
    if (p.x() > 25) p.x() = -5;
    sum += w->distance(p, 15.0, DistanceTo::NotGround);
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_Distance);

void BM_WorldLoad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(World::load(std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/indoor_gate.yaml"));
}
BENCHMARK(BM_WorldLoad)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
