// The fault scenarios of configs/faults/ (docs/faults.md), flown on the real
// plugins: each must end in its expected safe state, without a collision,
// with the event in the log and nothing recorded lost.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "kestrel/config.hpp"
#include "kestrel/executive.hpp"
#include "kestrel/loader.hpp"
#include "kestrel/recorder.hpp"

namespace fs = std::filesystem;
using kestrel::Json;

namespace {

struct Scenario {
  std::string name;
  std::vector<std::string> modes;  ///< the supervisor's modes, in order ("to" of each failsafe event)
  std::string first_cause;         ///< a word of the first event's cause
  bool mission_finished;           ///< every task done despite the fault
  /// The flight modes (flight_mode.hpp) the loop went through, in order ("to" of each change); the
  /// last is the end state.
  std::vector<std::string> flight_modes;
};

std::ostream& operator<<(std::ostream& os, const Scenario& s) { return os << s.name; }

struct Flight {
  Json summary;
  std::vector<Json> records;  ///< flight.jsonl, every line
  std::string dir;
  std::shared_ptr<void> cleanup;  ///< removes dir with the last copy (a recording is tens of MB)
};

/// `edit` changes the loaded config before the flight (a variant of the scenario).
Flight fly(const std::string& name, const std::function<void(kestrel::PipelineConfig&)>& edit = {}) {
  kestrel::PluginRegistry reg({KESTREL_PLUGIN_DIR});
  auto cfg = kestrel::load_pipeline(std::string(KESTREL_SOURCE_DIR) + "/configs/faults/" + name + ".yaml", reg);
  if (edit) edit(cfg);
  kestrel::RunOptions o;
  // The process id in the name: ctest -j may fly one scenario in two tests at once.
  o.out_dir = (fs::temp_directory_path() / ("kestrel_fault_" + name + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(o.out_dir);
  o.progress = false;
  Flight f;
  f.summary = kestrel::run_pipeline(cfg, reg, o).summary;
  f.dir = o.out_dir;
  f.cleanup = std::shared_ptr<void>(nullptr, [dir = f.dir](void*) { fs::remove_all(dir); });
  std::ifstream in(o.out_dir + "/flight.jsonl");
  std::string line;
  while (std::getline(in, line)) f.records.push_back(Json::parse(line));  // throws on a torn line
  return f;
}

std::vector<std::string> flight_modes_of(const Json& summary) {
  std::vector<std::string> m;
  for (const Json& c : summary["flight_modes"]) m.push_back(c["to"]);
  return m;
}

std::vector<std::string> modes_of(const Json& summary) {
  std::vector<std::string> m;
  for (const Json& e : summary["failsafes"]) m.push_back(e["to"]);
  return m;
}

class FaultScenario : public ::testing::TestWithParam<Scenario> {};

TEST_P(FaultScenario, EndsInItsSafeStateWithoutCollisionAndLogsIt) {
  const Scenario& sc = GetParam();
  const Flight f = fly(sc.name);
  const Json& s = f.summary;
  SCOPED_TRACE(s.dump(1).substr(0, 4000));

  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_EQ(modes_of(s), sc.modes);
  ASSERT_FALSE(s["failsafes"].empty());
  EXPECT_NE(s["failsafes"][0]["cause"].get<std::string>().find(sc.first_cause), std::string::npos);

  bool all_done = s["tasks"].size() == 4;  // base.yaml's four tasks
  for (const Json& t : s["tasks"]) all_done = all_done && t["ok"].get<bool>();
  EXPECT_EQ(all_done, sc.mission_finished);
  EXPECT_EQ(flight_modes_of(s), sc.flight_modes);
  ASSERT_FALSE(sc.flight_modes.empty());
  EXPECT_EQ(s["flight_mode"], sc.flight_modes.back());
  // The mode records of flight.jsonl are the summary's changes, each leaving the mode the last one entered.
  std::string mode = "standby";
  size_t changes = 0;
  for (const Json& r : f.records) {
    if (r["ch"] != "mode") continue;
    ASSERT_LT(changes, s["flight_modes"].size());
    EXPECT_EQ(r["from"], mode);
    EXPECT_EQ(r["event"], s["flight_modes"][changes]["event"]);
    EXPECT_EQ(r["to"], s["flight_modes"][changes]["to"]);
    mode = r["to"];
    ++changes;
  }
  EXPECT_EQ(changes, s["flight_modes"].size());
  // Whatever happened, the vehicle ends on the ground, disarmed or landed.
  const Json& last_cmd = *std::find_if(f.records.rbegin(), f.records.rend(),
                                       [](const Json& r) { return r["ch"] == "command"; });
  EXPECT_FALSE(last_cmd["armed"].get<bool>());

  // The events are in the log as they are in the summary.
  size_t logged = 0;
  for (const Json& r : f.records) logged += r["ch"] == "failsafe";
  EXPECT_EQ(logged, s["failsafes"].size());
  // Nothing recorded lost: the log runs to the end of the flight, the sweeps read back whole.
  EXPECT_NEAR(f.records.back()["t"].get<double>(), s["mission_time_s"].get<double>(), 0.1);
  EXPECT_NO_THROW(kestrel::read_scans(f.dir + "/scans.bin"));
  EXPECT_TRUE(fs::exists(f.dir + "/summary.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FaultScenario,
    ::testing::Values(Scenario{"lidar_dropout", {"hold", "nominal"}, "odometry", true,
                               {"mission", "hold", "mission", "land", "mission_over"}},
                      // In the hold the estimator takes the diverged odometry back (a 1.6 m/s step of
                      // its velocity the IMU never felt): the IMU's check lands it blind.
                      Scenario{"odometry_jump", {"hold", "land", "disarm"}, "odometry_jump", false,
                               {"mission", "hold", "blind_descent", "disarmed"}},
                      // The command check misses it (the controller commands little): the IMU's sees it.
                      Scenario{"odometry_stuck", {"land", "disarm"}, "than the IMU measured", false,
                               {"mission", "failsafe_land", "blind_descent", "disarmed"}},
                      // Under both checks' limits in every window: the span of four sees it.
                      Scenario{"odometry_slip", {"land", "disarm"}, "drifted", false,
                               {"mission", "blind_descent", "disarmed"}},
                      Scenario{"imu_nan", {"land", "disarm"}, "imu_stale", false,
                               {"mission", "failsafe_land", "disarmed"}},
                      Scenario{"planner_fail", {"hold", "nominal"}, "planner_failing", true,
                               {"mission", "hold", "mission", "land", "mission_over"}},
                      Scenario{"planner_overrun", {"hold", "land", "disarm"}, "planner_failing", false,
                               {"mission", "hold", "failsafe_land", "disarmed"}},
                      // From 25 m the landing outlasts land_timeout: logged (land -> land), never disarmed in the air.
                      Scenario{"high_landing", {"hold", "land", "land", "disarm"}, "planner_failing", false,
                               {"mission", "hold", "failsafe_land", "disarmed"}},
                      Scenario{"plugin_throw", {"hold", "nominal"}, "mapping", true,
                               {"mission", "hold", "mission", "land", "mission_over"}},
                      // goal_in_obstacle and wall_appears have tests of their own, below.
                      Scenario{"plugin_throw_control", {"hold", "nominal"}, "control", true,
                               {"mission", "hold", "mission", "land", "mission_over"}},
                      Scenario{"hardware_throw", {"land", "disarm"}, "hardware_error", false,
                               {"mission", "failsafe_land", "disarmed"}},
                      Scenario{"estimator_stale", {"land", "disarm"}, "estimator_stale", false,
                               {"mission", "failsafe_land", "blind_descent", "disarmed"}},
                      Scenario{"hung_control", {"land", "disarm"}, "loop_stalled", false,
                               {"mission", "failsafe_land", "disarmed"}},
                      Scenario{"hung_estimation", {"land", "disarm"}, "loop_stalled", false,
                               {"mission", "failsafe_land", "disarmed"}},
                      // IMU stamps 2 s ahead are refused (they would look fresh), 2 s behind are stale.
                      Scenario{"clock_jump", {"land", "disarm"}, "imu_stale", false,
                               {"mission", "failsafe_land", "disarmed"}},
                      Scenario{"clock_jump_back", {"land", "disarm"}, "imu_stale", false,
                               {"mission", "failsafe_land", "disarmed"}}),
    [](const auto& info) { return info.param.name; });

// A slot call that hangs: the watchdog says where, on the watchdog's own
// source, and the loop, once back, lands after the hardware's failsafe.
TEST(FaultScenarioHang, TheWatchdogNamesTheHungCallAndTheHardwareTakesOver) {
  const Flight f = fly("hung_control");
  // Any of the watchdog's records: a slow machine (ThreadSanitizer) can
  // add others after it, the loop's own return among them.
  bool named = false;
  std::string said;
  for (const Json& r : f.records)
    if (r["ch"] == "log" && r.value("source", "") == "watchdog") {
      const std::string msg = r["msg"];
      said += msg + "\n";
      named = named || (msg.find("in its control call") != std::string::npos &&
                        msg.find("the hardware's own failsafe flies the vehicle") != std::string::npos);
    }
  EXPECT_TRUE(named) << "no watchdog record naming the control call; it said:\n" << said;
  EXPECT_EQ(f.summary["collisions"].get<int>(), 0);
}

namespace {
/// m, horizontally, from the true position at t0 to the last one of the flight.
double travelled_since(const Flight& f, double t0) {
  std::vector<Json> truth;
  for (const Json& r : f.records)
    if (r["ch"] == "truth" && r.contains("p")) truth.push_back(r);
  const auto at = std::find_if(truth.begin(), truth.end(), [&](const Json& r) { return r["t"].get<double>() >= t0; });
  if (at == truth.end()) return std::numeric_limits<double>::infinity();
  const Json& p0 = (*at)["p"];
  const Json& p1 = truth.back()["p"];
  return std::hypot(p1[0].get<double>() - p0[0].get<double>(), p1[1].get<double>() - p0[1].get<double>());
}
}  // namespace

// The odometry sticks at 17 s (configs/faults/odometry_stuck.yaml): the
// IMU's check fires within seconds and the blind descent brakes from the
// IMU's velocity, so the vehicle comes to rest near where it was. Without
// the check it flew on 12.6 m.
TEST(FaultScenarioOdometryStuck, TheVehicleStopsNearWhereTheOdometryStuck) {
  const Flight f = fly("odometry_stuck");
  ASSERT_FALSE(f.summary["failsafes"].empty());
  const double fired = f.summary["failsafes"][0]["t"];
  EXPECT_LT(fired - 17.0, 3.0);
  EXPECT_LT(travelled_since(f, 17.0), 4.0) << "from where the odometry stuck to the touchdown";
  EXPECT_EQ(f.summary["collisions"].get<int>(), 0);
}

// The odometry slips 0.3 m/s^2 behind from 17 s (configs/faults/
// odometry_slip.yaml): the slow-slip statistic fires within a span and a
// window, and the vehicle lands near where it began to slip. Without it
// (imu_drift_span 0) it flew on and came to rest 48.6 m away.
TEST(FaultScenarioOdometrySlip, TheSlipIsSeenWithinASpanAndTheVehicleLandsNear) {
  const Flight f = fly("odometry_slip");
  ASSERT_FALSE(f.summary["failsafes"].empty());
  const double fired = f.summary["failsafes"][0]["t"];
  EXPECT_LT(fired - 17.0, 10.0);
  EXPECT_LT(travelled_since(f, 17.0), 10.0) << "from where the odometry began to slip to the touchdown";
  EXPECT_EQ(f.summary["collisions"].get<int>(), 0);
}

// The flight controller's clock 2 s ahead: the executive says once why it
// refuses the samples, and records none of them.
TEST(FaultScenarioClockJump, SamplesStampedAheadOfTheLoopAreRefusedAndSaidSo) {
  const Flight f = fly("clock_jump");
  int said = 0;
  for (const Json& r : f.records) {
    if (r["ch"] == "log" && r.value("source", "") == "hardware" &&
        r["msg"].get<std::string>().find("s ahead of the loop's clock") != std::string::npos)
      ++said;
    if (r["ch"] == "imu") {
      EXPECT_LT(r["t"].get<double>(), 12.0) << "a sample of the jumped clock was recorded";
    }
  }
  EXPECT_EQ(said, 1);
}

// The goal inside a container: the vehicle must stop short and the goto time
// out (the planner may call the goal invalid once the walls are seen: a hold
// that clears again), then land. Never a collision, never below the planning
// floor.
TEST(FaultScenarioGoal, GoalInsideAnObstacleTimesOutWithoutCollision) {
  const Flight f = fly("goal_in_obstacle");
  const Json& s = f.summary;
  SCOPED_TRACE(s.dump(1).substr(0, 4000));
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  const std::vector<std::string> modes = modes_of(s);
  ASSERT_GE(modes.size(), 2u);
  EXPECT_EQ(std::vector<std::string>(modes.end() - 2, modes.end()), (std::vector<std::string>{"land", "disarm"}));
  bool mission_failed = false;
  for (const Json& e : s["failsafes"])
    mission_failed = mission_failed || e["cause"].get<std::string>().find("mission failed") != std::string::npos;
  EXPECT_TRUE(mission_failed);
  // The failed mission is over, then the supervisor lands it.
  const std::vector<std::string> flown = flight_modes_of(s);
  ASSERT_GE(flown.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(flown.end() - 3, flown.end()),
            (std::vector<std::string>{"mission_over", "failsafe_land", "disarmed"}));
  // Plans never dip into the unseen space below the ground (the planning floor is
  // 0.5 m above the take-off point; before it, plans came up into the container from below).
  for (const Json& r : f.records) {
    if (r["ch"] != "plan") continue;
    for (const Json& q : r["points"]) ASSERT_GE(q[2].get<double>(), 0.5) << r.dump().substr(0, 300);
  }
}

// A goal 0.9 m from a container's side, inside the lattice's d_min of 1 m:
// moved within the goto's relax to the nearest point that keeps the
// clearance, and reached there. The goal asked for stays the one judged
// (goal_error_m); the move is in the task's result.
TEST(FaultScenarioGoal, GoalBesideAWallIsMovedWithinRelaxAndReached) {
  const Flight f = fly("goal_beside_wall");
  const Json& s = f.summary;
  SCOPED_TRACE(s.dump(1).substr(0, 4000));
  EXPECT_TRUE(s["success"].get<bool>()) << s["failure"];
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  EXPECT_TRUE(s["failsafes"].empty());
  const Json& go = s["tasks"][1];
  ASSERT_EQ(go["type"], "goto");
  EXPECT_EQ(go["goal"], Json({-14.0, 7.88, 1.5}));
  ASSERT_TRUE(go.contains("moved_m"));
  const double moved = go["moved_m"].get<double>();
  EXPECT_GT(moved, 0.0);
  EXPECT_LE(moved, 0.5 + 1e-9);
  EXPECT_LT(go["moved_to"][1].get<double>(), 7.88) << "away from the container's side at y = 8.78";
  EXPECT_NE(go["moved_because"].get<std::string>().find("inside the planner's clearance"), std::string::npos);
  // Judged by the truth against the goal asked for: about the move (the ground-truth odometry's 1 cm aside).
  EXPECT_NEAR(s["goal_error_m"].get<double>(), moved, 0.3);
  int said = 0;
  for (const Json& r : f.records)
    if (r["ch"] == "log" && r["source"] == "mission" && r["msg"].get<std::string>().find("flying to") != std::string::npos)
      ++said;
  EXPECT_EQ(said, 1) << "the move is logged once, and kept while it keeps its clearance";
}

// Success is the estimate's; the truth judges each reached goal too
// (mission.goal_miss_fraction, goal_miss_floor). With a floor of 0.1 m the
// 0.375 m move misses the goal asked for: the run fails, naming it.
TEST(FaultScenarioGoal, AGoalTheTruthMissesFailsTheRun) {
  const Flight f = fly("goal_beside_wall", [](kestrel::PipelineConfig& c) {
    c.mission.goal_miss_fraction = 0.001;
    c.mission.goal_miss_floor = 0.1;
  });
  const Json& s = f.summary;
  SCOPED_TRACE(s.dump(1).substr(0, 4000));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_TRUE(s["failsafes"].empty()) << "the flight itself was flown as planned";
  const std::string failure = s["failure"];
  EXPECT_EQ(failure.rfind("goal missed by the truth: goto 2 was reached by the estimate ", 0), 0u) << failure;
  EXPECT_NE(failure.find("(limit 0.1 m"), std::string::npos) << failure;
  EXPECT_GT(s["goal_error_m"].get<double>(), 0.1);
}

// The same goal with relax: 0: every planner refuses it, and the supervisor
// holds and lands the vehicle short of it (planner_failing), as before the move existed.
TEST(FaultScenarioGoal, GoalBesideAWallWithoutRelaxIsRefusedAndLanded) {
  const Flight f = fly("goal_beside_wall", [](kestrel::PipelineConfig& c) { c.mission.tasks[1].params.set("relax", 0.0); });
  const Json& s = f.summary;
  SCOPED_TRACE(s.dump(1).substr(0, 4000));
  EXPECT_FALSE(s["success"].get<bool>());
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  bool failing = false;
  for (const Json& e : s["failsafes"])
    failing = failing || e["cause"].get<std::string>().find("planner_failing") != std::string::npos;
  EXPECT_TRUE(failing);
  EXPECT_EQ(flight_modes_of(s).back(), "disarmed");
  EXPECT_FALSE(s["tasks"].size() > 1 && s["tasks"][1].contains("moved_m"));
}

// A wall rising across the planned path is an obstacle, not a fault: the map
// marks it, a replan goes around it, and the mission finishes untroubled. On
// the way back, from 3 m east of the 10 m wall, the LiDAR (+-45 deg) sees it
// only up to 4.5 m: voxel_window remembers the top it saw from afar
// (remember_unobserved), where the plain 30-scan window forgot it and the
// lattice planned over the unseen top into the wall.
TEST(FaultScenarioWall, ReplansAroundAWallThatRisesAcrossThePath) {
  const Flight f = fly("wall_appears");
  const Json& s = f.summary;
  SCOPED_TRACE(s.dump(1).substr(0, 4000));
  EXPECT_TRUE(s["success"].get<bool>()) << s["failure"];
  EXPECT_EQ(s["collisions"].get<int>(), 0);
  // The first plan runs straight through x = 8.5 (the wall is not there yet);
  // a later plan towards the same goal keeps clear of the wall's line.
  bool straight_first = false, around_later = false;
  for (const Json& r : f.records) {
    if (r["ch"] != "plan" || r["status"] != "exact_solution" || r["goal"][0].get<double>() < 11) continue;
    double min_gap = 1e9;  // distance of the plan from the wall's segment x = 8.5, |y| <= 3.5, z <= 10
    for (const Json& q : r["points"]) {
      const double x = q[0], y = q[1], z = q[2];
      const double dy = std::max(0.0, std::abs(y) - 3.5), dz = std::max(0.0, z - 10.0);
      min_gap = std::min(min_gap, std::sqrt((x - 8.5) * (x - 8.5) + dy * dy + dz * dz));
    }
    if (r["t"].get<double>() < 9.0 && min_gap < 0.3) straight_first = true;
    if (r["t"].get<double>() > 9.5 && min_gap > 1.0) around_later = true;
  }
  EXPECT_TRUE(straight_first);
  EXPECT_TRUE(around_later);
}

}  // namespace
