// Time per 128 x 1024 sweep of MARS and of the GICP baseline, on one core,
// in the same run on the same sweeps (a flight through the box room at
// 1 m/s with motion distortion). Each benchmark iteration processes the
// next sweep of the flight; the odometry state carries over, as in flight.
// Counters: the final position error (correctness check) and keyframes.
// mars_per_scan/workers:1 is MARS on one thread, /workers:2 with its pool of
// two (the same estimates, bit for bit): the ratio is what the second core
// buys. Run with --benchmark_repetitions=5 and quote the median.
#include <benchmark/benchmark.h>

#include <memory>

#include "flight.hpp"
#include "mars_odometry.hpp"
#ifdef KESTREL_BENCH_WITH_GICP
#include "gicp_odometry.hpp"
#endif

using namespace kestrel;

namespace {
// 200 sweeps (20 s) recorded once and shared by both methods.
const std::vector<Scan>& flight_scans(std::vector<Iso3, Eigen::aligned_allocator<Iso3>>* truth_out = nullptr) {
  static std::vector<Scan> scans;
  static std::vector<Iso3, Eigen::aligned_allocator<Iso3>> truth;
  if (scans.empty()) {
    static const synth::BoxWorld world = synth::box_room();
    synth::Recorder rec{&world, {}, synth::lissajous(Vec3(0, 0, 2.0), 5.0, 3.0, 0.5, 1.0, 0.8)};
    rec.spec.range_noise = 0.015;
    for (int k = 0; k < 200; ++k) {
      scans.push_back(rec.scan(k));
      truth.push_back(rec.flight.base(scans.back().end_time()));
    }
  }
  if (truth_out) *truth_out = truth;
  return scans;
}

template <typename Odo, typename Cfg>
void run(benchmark::State& state, const Cfg& cfg = Cfg{}) {
  std::vector<Iso3, Eigen::aligned_allocator<Iso3>> truth;
  const auto& scans = flight_scans(&truth);
  std::unique_ptr<Odo> odo;
  size_t k = 0;
  double err = 0;
  for (auto _ : state) {
    if (!odo || k == scans.size()) {  // restart the flight (outside the timing)
      state.PauseTiming();
      odo = std::make_unique<Odo>(cfg, Iso3::Identity());
      k = 0;
      state.ResumeTiming();
    }
    ImuSample imu;  // gravity-aligned start, as in flight
    imu.t = scans[k].stamp;
    imu.orientation = Quat(truth[k].rotation());
    odo->add_imu(imu);
    const OdometryEstimate e = odo->process(scans[k]);
    // Estimates are relative to the first base pose.
    err = (e.pose.position - truth[0].rotation().transpose() * (truth[k].translation() - truth[0].translation())).norm();
    ++k;
    benchmark::DoNotOptimize(e);
  }
  state.counters["points_per_scan"] = static_cast<double>(scans[0].points.size());
  state.counters["last_position_error_m"] = err;
}
void mars_per_scan(benchmark::State& state) {
  mars::MarsConfig cfg;
  cfg.workers = static_cast<int>(state.range(0));
  run<mars::MarsOdometry>(state, cfg);
}
#ifdef KESTREL_BENCH_WITH_GICP
void gicp_per_scan(benchmark::State& state) { run<gicp::GicpOdometry>(state, gicp::GicpConfig{}); }
#endif

// The local map's keyframe insertion on its own: the flight's sweeps, each
// with its true poses (at the sweep's end: the map's statistics, not the
// deskewing, are what is timed), as keyframes every 5th sweep. Every 10th
// keyframe moves the sensor far enough to recentre, which rebuilds the map
// from all 10 keyframes, as the flights do about once per 10 keyframes.
void local_map_keyframe(benchmark::State& state) {
  std::vector<Iso3, Eigen::aligned_allocator<Iso3>> truth;
  const auto& scans = flight_scans(&truth);
  std::vector<std::vector<Eigen::Vector3f>> keyframes;
  for (size_t k = 0; k < scans.size(); k += 5) {
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(scans[k].points.size());
    for (const LidarPoint& p : scans[k].points) pts.push_back((truth[k] * Vec3(p.x, p.y, p.z)).cast<float>());
    keyframes.push_back(std::move(pts));
  }
  const mars::MarsConfig cfg;
  WorkerPool pool(static_cast<int>(state.range(0)));
  std::unique_ptr<mars::LocalSurfelMap> map;
  size_t k = 0;
  int rebuilds = 0;
  for (auto _ : state) {
    if (!map || k == keyframes.size()) {
      state.PauseTiming();
      if (map) rebuilds += map->rebuilds();
      map = std::make_unique<mars::LocalSurfelMap>(cfg.grid, cfg.max_keyframes, cfg.min_surfel_points);
      k = 0;
      state.ResumeTiming();
    }
    // Jumps of 5 m every 10th keyframe: beyond the recentring margin.
    const Vec3 at = truth[k * 5].translation() + Vec3(5.0 * static_cast<double>(k / 10), 0, 0);
    map->add_keyframe(keyframes[k], at, &pool);
    ++k;
  }
  state.counters["points_per_keyframe"] = static_cast<double>(keyframes[0].size());
  state.counters["valid_surfels"] = static_cast<double>(map->valid_surfels());
  state.counters["rebuilds"] = static_cast<double>(rebuilds + map->rebuilds());
}
}  // namespace

BENCHMARK(mars_per_scan)->ArgName("workers")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK(local_map_keyframe)->ArgName("workers")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(200);
#ifdef KESTREL_BENCH_WITH_GICP
BENCHMARK(gicp_per_scan)->Unit(benchmark::kMillisecond)->Iterations(200);
#endif

BENCHMARK_MAIN();
