// bench_mapping: the paper's windowed voxel map against the OctoMap baseline
// on the same 128 x 1024 scans (synthetic hall, the paper's indoor scale), the
// nearest-obstacle query over 100,000 obstacles (k-d tree and bucket grid), and the local map's memory
// after a simulated 10-minute flight. Single-threaded throughout.
//
//   bench_mapping --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//   extra flags: --flight_seconds=600 (0 skips the flight),
//                --flight_octomap=0 (the flight without the OctoMap comparison, twice as fast)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "kestrel/mapping/lazy_obstacle_map.hpp"
#include "kestrel/mapping/octomap_mapper.hpp"
#include "kestrel/mapping/voxel_window.hpp"
#include "kestrel/obstacle_grid.hpp"
#include "synthetic_lidar.hpp"
#ifdef KESTREL_BENCH_WITH_SIM
#include "kestrel/sim/sim.hpp"
#endif

namespace {

using namespace kestrel;
using namespace kestrel::mapping;

struct ScanSet {
  std::vector<Vec3> origins;
  std::vector<std::vector<Vec3f>> points;
};

// A 1 m/s flight through the hall at 10 Hz, turning slowly: 40 sweeps.
const ScanSet& hall_scans() {
  static const ScanSet set = [] {
    ScanSet s;
    const synth::BoxWorld hall = synth::make_hall();
    synth::LidarModel lidar;  // OS-0-128: 128 x 1024, 50 m
    lidar.noise_sigma = 0.01;
    for (int i = 0; i < 40; ++i) {
      const Vec3 o(-6.0 + 0.1 * i, -1.0 + 0.05 * i, 1.5 + 0.01 * i);
      s.origins.push_back(o);
      s.points.push_back(synth::scan(hall, lidar, synth::pose_at(o, 0.02 * i), 7 + i));
    }
    return s;
  }();
  return set;
}

#ifdef KESTREL_BENCH_WITH_SIM
// The paper's indoor_gate world through the simulator's OS-0-128 model
// (noise, dropouts, grazing losses): 40 hover sweeps along the flight from
// the forecourt through the gate towards the observation pose.
const ScanSet& gate_scans() {
  static const ScanSet set = [] {
    ScanSet s;
    const sim::WorldPtr world = sim::World::load(std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/indoor_gate.yaml");
    const sim::LidarModel lidar{sim::LidarConfig()};
    sim::Rng rng(3);
    const Vec3 a(-6.0, 10.0, 2.0), b(14.0, 10.0, 2.5);
    for (int i = 0; i < 40; ++i) {
      const Iso3 T = synth::pose_at(a + (b - a) * (i / 39.0), 0.01 * i);
      const Scan sc = lidar.sweep(*world, [&](double) { return T; }, 20.0 + 0.1 * i, rng);
      std::vector<Vec3f> pts;
      pts.reserve(sc.points.size());
      for (const LidarPoint& p : sc.points) pts.push_back((T * Vec3(p.x, p.y, p.z)).cast<float>());
      s.origins.push_back(T.translation());
      s.points.push_back(std::move(pts));
    }
    return s;
  }();
  return set;
}
#endif

void voxel_window_insert(benchmark::State& state, const ScanSet& s) {
  VoxelWindowMap map{VoxelWindowConfig()};
  for (size_t i = 0; i < 30; ++i) map.insert(s.origins[i], s.points[i]);  // fill the window first
  size_t i = 0;
  for (auto _ : state) {
    map.insert(s.origins[i % s.origins.size()], s.points[i % s.origins.size()]);
    ++i;
  }
  const InsertStats& st = map.last_stats();
  state.counters["points"] = static_cast<double>(st.points);
  state.counters["rays"] = static_cast<double>(st.rays);
  state.counters["voxel_visits"] = static_cast<double>(st.traversed);
  state.counters["occupied"] = static_cast<double>(map.occupied_count());
  state.counters["observed"] = static_cast<double>(map.observed_count());
}
void BM_VoxelWindowInsert_Hall(benchmark::State& state) { voxel_window_insert(state, hall_scans()); }
BENCHMARK(BM_VoxelWindowInsert_Hall)->Unit(benchmark::kMillisecond);
#ifdef KESTREL_BENCH_WITH_SIM
void BM_VoxelWindowInsert_IndoorGate(benchmark::State& state) { voxel_window_insert(state, gate_scans()); }
BENCHMARK(BM_VoxelWindowInsert_IndoorGate)->Unit(benchmark::kMillisecond);
#endif

// What the plugin does per scan: insert, then hand out a snapshot whose
// nearest-obstacle grid is built on its first distance query (the planner asks at 1 Hz).
void BM_VoxelWindowInsertAndSnapshot(benchmark::State& state) {
  const ScanSet& s = hall_scans();
  VoxelWindowMap map{VoxelWindowConfig()};
  for (size_t i = 0; i < 30; ++i) map.insert(s.origins[i], s.points[i]);
  size_t i = 0;
  for (auto _ : state) {
    map.insert(s.origins[i % s.origins.size()], s.points[i % s.origins.size()]);
    ObstacleMapPtr snap = std::make_shared<LazyObstacleMap>(map.occupied_centres(), 0.25, static_cast<double>(i));
    benchmark::DoNotOptimize(snap);
    ++i;
  }
  state.counters["obstacles"] = static_cast<double>(map.occupied_count());
}
BENCHMARK(BM_VoxelWindowInsertAndSnapshot)->Unit(benchmark::kMillisecond);

// The same with the k-d tree built at every scan (the snapshot a 10 Hz consumer pays for).
void BM_VoxelWindowInsertAndKdTree(benchmark::State& state) {
  const ScanSet& s = hall_scans();
  VoxelWindowMap map{VoxelWindowConfig()};
  for (size_t i = 0; i < 30; ++i) map.insert(s.origins[i], s.points[i]);
  size_t i = 0;
  for (auto _ : state) {
    map.insert(s.origins[i % s.origins.size()], s.points[i % s.origins.size()]);
    ObstacleMapPtr snap = make_kdtree_obstacle_map(map.occupied_centres(), 0.25, static_cast<double>(i));
    benchmark::DoNotOptimize(snap);
    ++i;
  }
  state.counters["obstacles"] = static_cast<double>(map.occupied_count());
}
BENCHMARK(BM_VoxelWindowInsertAndKdTree)->Unit(benchmark::kMillisecond);

// A whole publish as a 10 Hz consumer pays for it: the snapshot of the
// current map built (k-d tree or bucket grid) and asked 1000 distances along
// the vehicle's surroundings (a planner's checks), per scan.
void insert_build_and_ask(benchmark::State& state, ObstacleMapPtr (*make)(std::vector<Vec3f>, double, double)) {
  const ScanSet& s = hall_scans();
  VoxelWindowMap map{VoxelWindowConfig()};
  for (size_t i = 0; i < 30; ++i) map.insert(s.origins[i], s.points[i]);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const Vec3& o = s.origins[i % s.origins.size()];
    map.insert(o, s.points[i % s.origins.size()]);
    ObstacleMapPtr snap = make(map.occupied_centres(), 0.25, static_cast<double>(i));
    for (int k = 0; k < 1000; ++k) sum += snap->distance(o + Vec3(2.0 * u(rng), u(rng), 0.25 * u(rng)));
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.counters["obstacles"] = static_cast<double>(map.occupied_count());
}
void BM_VoxelWindowInsertKdTreeAnd1000Queries(benchmark::State& state) {
  insert_build_and_ask(state, make_kdtree_obstacle_map);
}
void BM_VoxelWindowInsertGridAnd1000Queries(benchmark::State& state) {
  insert_build_and_ask(state, make_grid_obstacle_map);
}
BENCHMARK(BM_VoxelWindowInsertKdTreeAnd1000Queries)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoxelWindowInsertGridAnd1000Queries)->Unit(benchmark::kMillisecond);

void octomap_insert(benchmark::State& state, const ScanSet& s, bool discretize) {
  OctoMapConfig cfg;
  cfg.discretize = discretize;
  OctoMapMapper map(cfg);
  for (size_t i = 0; i < 5; ++i) map.insert(s.origins[i], s.points[i]);
  size_t i = 0;
  for (auto _ : state) {
    map.insert(s.origins[i % s.origins.size()], s.points[i % s.origins.size()]);
    ++i;
  }
  state.counters["leaves"] = static_cast<double>(map.leaf_count());
}
void BM_OctoMapInsert_Hall(benchmark::State& state) { octomap_insert(state, hall_scans(), false); }
void BM_OctoMapInsertDiscretized_Hall(benchmark::State& state) { octomap_insert(state, hall_scans(), true); }
BENCHMARK(BM_OctoMapInsert_Hall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapInsertDiscretized_Hall)->Unit(benchmark::kMillisecond);
#ifdef KESTREL_BENCH_WITH_SIM
void BM_OctoMapInsert_IndoorGate(benchmark::State& state) { octomap_insert(state, gate_scans(), false); }
void BM_OctoMapInsertDiscretized_IndoorGate(benchmark::State& state) { octomap_insert(state, gate_scans(), true); }
BENCHMARK(BM_OctoMapInsert_IndoorGate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapInsertDiscretized_IndoorGate)->Unit(benchmark::kMillisecond);
#endif

// 100,000 distinct voxel centres on the surfaces of random crates in a
// 64 x 64 x 16 m local map: obstacles as a voxel map reports them.
const std::vector<Vec3f>& hundred_thousand_obstacles() {
  static const std::vector<Vec3f> pts = [] {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(-32, 28), uz(0, 12), usz(0.5, 4.0);
    std::set<std::tuple<int, int, int>> keys;
    std::vector<Vec3f> out;
    while (out.size() < 100000) {
      const Vec3 lo(ux(rng), ux(rng), uz(rng));
      const Vec3 sz(usz(rng), usz(rng), usz(rng));
      const Eigen::Vector3i a = (lo / 0.25).array().floor().cast<int>();
      const Eigen::Vector3i b = ((lo + sz) / 0.25).array().floor().cast<int>();
      for (int x = a.x(); x <= b.x(); ++x)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int z = a.z(); z <= b.z(); ++z) {
            const bool surface = x == a.x() || x == b.x() || y == a.y() || y == b.y() || z == a.z() || z == b.z();
            if (!surface || out.size() >= 100000 || !keys.insert({x, y, z}).second) continue;
            out.push_back(((Vec3(x, y, z).array() + 0.5) * 0.25).matrix().cast<float>());
          }
    }
    return out;
  }();
  return pts;
}

std::vector<Vec3> query_points(size_t n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uxy(-32, 32), uz(0, 16);
  std::vector<Vec3> q(n);
  for (Vec3& p : q) p = Vec3(uxy(rng), uxy(rng), uz(rng));
  return q;
}

// One query per iteration, cycling over 4096 points spread uniformly over
// the map (most of them 1-5 m from the nearest obstacle).
void nearest_obstacle(benchmark::State& state, const ObstacleMapPtr& map) {
  const std::vector<Vec3> q = query_points(4096);
  size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    sum += map->distance(q[i++ & 4095]);
  }
  benchmark::DoNotOptimize(sum);
  state.counters["obstacles"] = static_cast<double>(map->centres().size());
}
void BM_NearestObstacleKdTree(benchmark::State& state) {
  nearest_obstacle(state, make_kdtree_obstacle_map(hundred_thousand_obstacles(), 0.25, 0.0));
}
void BM_NearestObstacleGrid(benchmark::State& state) {
  nearest_obstacle(state, make_grid_obstacle_map(hundred_thousand_obstacles(), 0.25, 0.0));
}
BENCHMARK(BM_NearestObstacleKdTree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NearestObstacleGrid)->Unit(benchmark::kMicrosecond);

void BM_KdTreeBuild100k(benchmark::State& state) {
  for (auto _ : state) {
    ObstacleMapPtr map = make_kdtree_obstacle_map(hundred_thousand_obstacles(), 0.25, 0.0);
    benchmark::DoNotOptimize(map);
  }
}
void BM_GridBuild100k(benchmark::State& state) {
  for (auto _ : state) {
    ObstacleMapPtr map = make_grid_obstacle_map(hundred_thousand_obstacles(), 0.25, 0.0);
    benchmark::DoNotOptimize(map);
  }
}
BENCHMARK(BM_KdTreeBuild100k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridBuild100k)->Unit(benchmark::kMillisecond);

// A 10-minute flight at 1 m/s through a chain of halls: the local map's
// memory must stay bounded. OctoMap gets every 10th scan (1 Hz), which covers
// the same ground: its memory grows with the area seen, not the scan count.
void simulated_flight(double seconds, bool with_octomap) {
  const int scans = static_cast<int>(seconds * 10.0);
  synth::LidarModel lidar;
  VoxelWindowMap vw{VoxelWindowConfig()};
  OctoMapMapper om{OctoMapConfig()};
  size_t vw_peak = 0;
  std::printf("\nsimulated flight: %d scans of %d x %d at 10 Hz, 1 m/s\n", scans, lidar.rings, lidar.columns);
  for (int i = 0; i < scans; ++i) {
    const double x = 0.1 * i;
    // One long hall: the 40 m hall's pillars and crates repeat along x (its
    // partition wall left out); the copies around the vehicle are cast.
    const double hall_x = std::floor((x + 20.0) / 40.0) * 40.0;
    const synth::BoxWorld one = synth::make_hall();
    synth::BoxWorld w;
    w.has_room = true;
    w.room = one.room;
    w.room.min.x() = -1e4;
    w.room.max.x() = 1e4;
    for (double dx : {hall_x - 40.0, hall_x, hall_x + 40.0})
      for (size_t k = 0; k + 3 < one.solids.size(); ++k) {
        Box b = one.solids[k];
        b.min.x() += dx;
        b.max.x() += dx;
        w.solids.push_back(b);
      }
    const Vec3 o(x, 6.0 * std::sin(0.01 * i), 1.5 + 0.5 * std::sin(0.003 * i));
    const auto pts = synth::scan(w, lidar, synth::pose_at(o, 0.002 * i), i + 1);
    vw.insert(o, pts);
    vw_peak = std::max(vw_peak, vw.memory_bytes());
    if (with_octomap && i % 10 == 0) om.insert(o, pts);
    if (i % 1000 == 0 || i == scans - 1) {
      std::printf("  t=%6.1f s  voxel_window %7.1f MiB (occupied %zu)", 0.1 * i, vw.memory_bytes() / 1048576.0,
                  vw.occupied_count());
      if (with_octomap) std::printf("   octomap %7.1f MiB (%zu leaves)", om.memory_bytes() / 1048576.0, om.leaf_count());
      std::printf("\n");
    }
  }
  std::printf("voxel_window local map after %.0f s: %.1f MiB (peak %.1f MiB)\n", seconds,
              vw.memory_bytes() / 1048576.0, vw_peak / 1048576.0);
  if (with_octomap) std::printf("octomap tree after %.0f s: %.1f MiB\n", seconds, om.memory_bytes() / 1048576.0);
}

}  // namespace

int main(int argc, char** argv) {
  double flight_seconds = 600.0;
  bool flight_octomap = true;
  std::vector<char*> args;
  // Progress lines of the (long) flight show up as they happen, also in a log file.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--flight_seconds=", 17) == 0)
      flight_seconds = std::atof(argv[i] + 17);
    else if (std::strncmp(argv[i], "--flight_octomap=", 17) == 0)
      flight_octomap = std::atoi(argv[i] + 17) != 0;
    else
      args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (flight_seconds > 0) simulated_flight(flight_seconds, flight_octomap);
  return 0;
}
