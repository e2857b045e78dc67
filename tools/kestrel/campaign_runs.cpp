// Materialising and flying a campaign's runs: one folder per run with the
// config it flies (an include of the mission plus the run's draws), flown by
// a child `kestrel run` so that a crashing plugin costs one run, not the campaign.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <cstring>
#include <map>
#include <sstream>

#include "campaign.hpp"
#include "kestrel/portable_random.hpp"
#include "kestrel/sim/world_generator.hpp"
#include "kestrel/sim/world_io.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace kestrel::cli {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

// The run's config: the mission (or the pipeline plus a generated world and
// its mission) with this run's seed and randomised hardware.
std::string run_config(const CampaignConfig& c, const CampaignWorld& w, uint64_t seed, const std::string& dir) {
  // Portable draws (kestrel/portable_random.hpp): the same seed and world name
  // give the same config on every node, whatever its standard library.
  std::mt19937_64 rng(seed * 7919 + fnv1a64(w.name));
  auto draw = [&](const Range& r) { return portable_uniform(rng, r.lo, r.hi); };
  std::ostringstream y;
  y << "# Campaign " << c.name << ", world " << w.name << ", seed " << seed << " (written by kestrel campaign)\n";
  const std::string base = w.mission.empty() ? c.pipeline : w.mission;
  if (c.profiles.empty()) {
    y << "include: " << base << "\n";
  } else {  // the profiles after the mission: theirs are the sensor and vehicle settings
    y << "include: [" << base;
    for (const std::string& p : c.profiles) y << ", " << p;
    y << "]\n";
  }
  y << "seed: " << seed << "\n";
  y << "hardware:\n  params:\n";
  for (const auto& [key, r] : c.hardware) y << "    " << key << ": " << num(draw(r)) << "\n";
  if (c.wind_speed.hi > 0) {
    const double speed = draw(c.wind_speed), dir_angle = draw({0, 2 * M_PI});
    y << "    wind_mean: " << vec(Vec3(speed * std::cos(dir_angle), speed * std::sin(dir_angle), 0)) << "\n";
  }
  if (!w.generate.empty()) {
    sim::GeneratorParams gp;
    gp.length = w.size[0];
    gp.width = w.size[1];
    gp.height = w.size[2];
    gp.density = w.density;
    const sim::WorldSpec spec = sim::generate_world(sim::world_kind(w.generate), seed, gp);
    std::ofstream(dir + "/world.yaml") << sim::to_yaml(spec);
    const Pose& goal = spec.poses.at("goal");
    VehicleState s;
    s.orientation = goal.orientation;
    y << "world: world.yaml\n";
    // The operator's geofence: the site, and under its roof if it has one.
    Vec3 fence_max = spec.bounds.max;
    if (spec.flight_ceiling) fence_max.z() = std::min(fence_max.z(), *spec.flight_ceiling);
    y << "supervisor: {geofence_min: " << vec(spec.bounds.min) << ", geofence_max: " << vec(fence_max) << "}\n";
    y << "mission:\n  name: " << w.name << "\n  max_time: " << num(c.max_time) << "\n  tasks:\n";
    y << "    - {type: takeoff, altitude: 1.5}\n";
    // The goto may take the whole mission's time: its own default (120 s) is
    // shorter than the flight through a 120 m tunnel at 1 m/s, which failed
    // as "timeout" metres before the goal with the estimate 0.2 m off.
    y << "    - {type: goto, position: " << vec(goal.position) << ", yaw: " << num(s.yaw())
      << ", tolerance: 0.3, timeout: " << num(std::min(c.max_time, 1e4)) << "}\n";  // the goto's own limit
    y << "    - {type: land}\n";
  }
  // The campaign keeps summaries and logs, not sweeps.
  y << "recorder: {scan_decimation: 0}\n";
  return y.str();
}

pid_t spawn(const CampaignRun& r) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string cfg = r.dir + "/config.yaml", out = r.dir, log = r.dir + "/log.txt";
  std::vector<std::string> argv_s = {self, "run", cfg, "--out", out, "--quiet", "--no-report"};
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, self.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + self + ": " + std::strerror(rc));
  return pid;
}

// The row of one finished run, from its summary.json (or the lack of one).
Json row_of(const CampaignRun& r, int status) {
  Json row = {{"world", r.world}, {"kind", r.kind}, {"seed", r.seed}, {"dir", r.dir}};
  std::ifstream in(r.dir + "/summary.json");
  Json s;
  try {
    if (in) s = Json::parse(in);
  } catch (const std::exception&) {
    s = Json();
  }
  if (!s.is_object()) {
    const std::string why = WIFSIGNALED(status) ? "crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
                                                : "no summary (exit " + std::to_string(WEXITSTATUS(status)) + ")";
    row.update({{"success", false}, {"failure", why}, {"collisions", 0}, {"failsafes", 0}, {"crashed", true}});
    return row;
  }
  Json causes = Json::array();
  for (const Json& e : s["failsafes"]) causes.push_back(e.value("cause", ""));
  row.update({{"success", s.value("success", false)}, {"failure", s.value("failure", "")},
              {"collisions", s.value("collisions", 0)}, {"failsafes", s["failsafes"].size()},
              {"failsafe_causes", causes}, {"mission_time_s", s.value("mission_time_s", 0.0)},
              {"max_tracking_error_m", s.value("max_tracking_error_m", 0.0)},
              {"min_clearance_m", s.value("min_clearance_m", Json())}, {"wall_time_s", s.value("wall_time_s", 0.0)},
              {"crashed", false}});
  return row;
}

}  // namespace

std::vector<CampaignRun> materialise_runs(const CampaignConfig& c, const std::string& out_dir, int shard,
                                          int shard_count, bool resume) {
  std::vector<CampaignRun> runs;
  size_t index = 0;
  for (const CampaignWorld& w : c.worlds)
    for (int k = 0; k < c.seeds; ++k, ++index) {
      if (static_cast<int>(index % shard_count) != shard) continue;
      CampaignRun r;
      r.world = w.name;
      r.kind = w.generate.empty() ? "paper" : w.generate;
      r.seed = c.first_seed + k;
      r.dir = fs::absolute(fs::path(out_dir) / "runs" / w.name / std::to_string(r.seed)).string();
      fs::create_directories(r.dir);
      const std::string config = run_config(c, w, r.seed, r.dir);
      if (resume && fs::exists(r.dir + "/summary.json")) {
        std::ifstream old(r.dir + "/config.yaml");
        const std::string before((std::istreambuf_iterator<char>(old)), std::istreambuf_iterator<char>());
        r.kept = before == config;
      }
      if (!r.kept) std::ofstream(r.dir + "/config.yaml") << config;
      runs.push_back(r);
    }
  std::stable_sort(runs.begin(), runs.end(), [](const CampaignRun& a, const CampaignRun& b) { return a.seed < b.seed; });
  return runs;
}

std::vector<Json> fly_runs(const std::vector<CampaignRun>& runs, int jobs) {
  std::vector<Json> rows(runs.size());
  std::map<pid_t, size_t> running;
  size_t next = 0, done = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].kept) continue;
    rows[i] = row_of(runs[i], 0);
    ++done;
  }
  if (done) std::cerr << "kestrel campaign: " << done << " runs kept from before (--resume)\n";
  while (done < runs.size()) {
    for (;;) {
      while (next < runs.size() && runs[next].kept) ++next;
      if (static_cast<int>(running.size()) >= jobs || next >= runs.size()) break;
      fs::remove(runs[next].dir + "/summary.json");
      running[spawn(runs[next])] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const CampaignRun& r = runs[it->second];
    rows[it->second] = row_of(r, status);
    running.erase(it);
    ++done;
    const Json& row = rows[&r - runs.data()];
    std::cerr << "[" << done << "/" << runs.size() << "] " << r.world << " seed " << r.seed << ": "
              << (row["success"].get<bool>() ? "ok" : "FAILED: " + row["failure"].get<std::string>()) << "\n";
  }
  return rows;
}

}  // namespace kestrel::cli
