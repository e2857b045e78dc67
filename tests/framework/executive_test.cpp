// The executive end to end on the framework's test plugins: a mission flies,
// the same seed gives the same recording, watchdogs escalate, faults are
// survived and logged, and a killed run leaves a readable log.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "kestrel/config.hpp"
#include "kestrel/executive.hpp"
#include "kestrel/stop_signal.hpp"
#include "test_util.hpp"

using namespace kestrel;
using kestrel::test::kHopMission;
using kestrel::test::read_file;
using kestrel::test::TempDir;
using kestrel::test::testbed_pipeline;

namespace {
const PluginRegistry& registry() {
  static PluginRegistry r({KESTREL_TEST_PLUGIN_DIR}, false);
  return r;
}

RunResult fly(const std::string& yaml, const std::string& out, const std::string& extra_paths = "") {
  TempDir d;
  std::string text = yaml;
  if (!extra_paths.empty()) text.replace(text.find("plugin_paths: ["), 15, "plugin_paths: [" + extra_paths + ", ");
  const PipelineConfig cfg = load_pipeline(d.write("p.yaml", text), registry());
  RunOptions o;
  o.out_dir = out;
  o.progress = false;
  return run_pipeline(cfg, registry(), o);
}

/// `kestrel run CONFIG --realtime` in a child process, its output discarded.
pid_t spawn_realtime_run(const std::string& cfg, const std::string& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl(KESTREL_CLI, KESTREL_CLI, "run", cfg.c_str(), "--realtime", "--quiet", "--out", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

std::vector<Json> channel(const std::string& dir, const std::string& ch) {
  std::vector<Json> out;
  std::ifstream in(dir + "/flight.jsonl");
  for (std::string l; std::getline(in, l);) {
    Json j = Json::parse(l);
    if (j["ch"] == ch) out.push_back(j);
  }
  return out;
}

std::vector<std::string> modes_entered(const Json& summary) {
  std::vector<std::string> v;
  for (const auto& e : summary["failsafes"]) v.push_back(e["to"]);
  return v;
}
}  // namespace

TEST(Executive, HopMissionFliesEveryTask) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission), out.path());
  EXPECT_TRUE(r.success) << r.failure;
  ASSERT_EQ(r.summary["tasks"].size(), 4u);
  for (const auto& t : r.summary["tasks"]) EXPECT_TRUE(t["ok"].get<bool>()) << t.dump();
  EXPECT_EQ(r.summary["collisions"], 0);
  EXPECT_GE(r.summary["replans"].get<int>(), 1);
  EXPECT_LT(r.summary["max_tracking_error_m"].get<double>(), 1.0);
  EXPECT_EQ(r.summary["pipeline"]["planning"], "straight_line");
  // Every record of the loop's own was queued plain and made JSON by the recorder (issue 25).
  EXPECT_EQ(r.summary["loop_json_records"], 0);
  for (const char* ch : {"waypoint", "mode", "log", "plan", "state", "command"})
    EXPECT_FALSE(channel(out.path(), ch).empty()) << ch;
  const Json wp = channel(out.path(), "waypoint").back();
  EXPECT_EQ(wp["p"].size(), 3u);
  EXPECT_TRUE(wp["status"].is_string() && wp["phase"].is_string()) << wp.dump();
  const Json mode = channel(out.path(), "mode").front();
  for (const char* k : {"from", "event", "to", "cause"}) EXPECT_TRUE(mode[k].is_string()) << mode.dump();
  const Json plan = channel(out.path(), "plan").front();
  EXPECT_FALSE(plan["points"].empty()) << plan.dump();
  EXPECT_EQ(plan["goal"].size(), 3u);
  // The goto ended at the goal.
  const auto truth = channel(out.path(), "truth");
  ASSERT_FALSE(truth.empty());
  EXPECT_LT(truth.back()["p"][2].get<double>(), 0.2);  // landed
}

TEST(Executive, LandingStartsAtTheLastGoalNotAtAnEarlierHold) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline("    - {type: takeoff, altitude: 1.5}\n    - {type: hover, duration: 1}\n"
                                           "    - {type: goto, position: [3, 1, 1.5], tolerance: 0.3}\n    - {type: land}\n"),
                          out.path());
  EXPECT_TRUE(r.success) << r.failure;
  const auto truth = channel(out.path(), "truth");
  ASSERT_FALSE(truth.empty());
  // Landed below the goto's goal, not back at the hover point (0, 0).
  EXPECT_NEAR(truth.back()["p"][0].get<double>(), 3.0, 0.35);
  EXPECT_NEAR(truth.back()["p"][1].get<double>(), 1.0, 0.35);
  // Where the vehicle truly was when its estimate reached the goal: the goto's tolerance and the estimate's error.
  ASSERT_TRUE(r.summary["goal_error_m"].is_number()) << r.summary["goal_error_m"].dump();
  EXPECT_LT(r.summary["goal_error_m"].get<double>(), 0.35);
  const Json& go = r.summary["tasks"][2];
  EXPECT_EQ(go["type"], "goto");
  EXPECT_EQ(go["goal"], Json::array({3.0, 1.0, 1.5})) << go.dump();
}

TEST(Executive, SummaryJsonHasTheContractedFields) {
  TempDir out;
  fly(testbed_pipeline(kHopMission), out.path());
  const Json s = Json::parse(read_file(out.path() + "/summary.json"));
  for (const char* k : {"success", "collisions", "mission_time_s", "min_clearance_m", "goal_error_m", "max_tracking_error_m", "replans",
                        "plan_time_ms", "pipeline", "modules", "failsafes", "tasks", "loop_json_records"})
    EXPECT_TRUE(s.contains(k)) << k;
  for (const char* k : {"median", "p95", "max"}) EXPECT_TRUE(s["plan_time_ms"].contains(k)) << k;
}

TEST(Executive, SameSeedGivesIdenticalRecording) {
  TempDir a, b, d;
  const PipelineConfig cfg = load_pipeline(d.write("p.yaml", testbed_pipeline(kHopMission)), registry());
  RunOptions o;
  o.progress = false;
  o.out_dir = a.path();
  run_pipeline(cfg, registry(), o);
  o.out_dir = b.path();
  run_pipeline(cfg, registry(), o);
  const std::string fa = read_file(a.path() + "/flight.jsonl");
  ASSERT_GT(fa.size(), 10000u);
  EXPECT_TRUE(fa == read_file(b.path() + "/flight.jsonl"));
  EXPECT_TRUE(read_file(a.path() + "/scans.bin") == read_file(b.path() + "/scans.bin"));
}

TEST(Executive, SilentOdometryTripsWatchdogThenHoldThenLand) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission, "", "{}", "{stop_at: 6.0}"), out.path());
  EXPECT_FALSE(r.success);
  const auto modes = modes_entered(r.summary);
  ASSERT_GE(modes.size(), 3u) << r.summary["failsafes"].dump();
  EXPECT_EQ(modes[0], "hold");
  EXPECT_EQ(modes[1], "land");
  EXPECT_EQ(modes[2], "disarm");
  EXPECT_NE(r.summary["failsafes"][0]["cause"].get<std::string>().find("odometry_stale"), std::string::npos);
  // ... and in the log, with its cause.
  const auto logged = channel(out.path(), "failsafe");
  ASSERT_GE(logged.size(), 3u);
  EXPECT_EQ(logged[0]["to"], "hold");
  EXPECT_NEAR(logged[0]["t"].get<double>(), 6.6, 0.2);
}

TEST(Executive, NanImuIsRejectedAndLands) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission, "", "{nan_imu_at: 4.0}"), out.path());
  EXPECT_FALSE(r.success);
  const auto modes = modes_entered(r.summary);
  ASSERT_FALSE(modes.empty());
  EXPECT_EQ(modes[0], "land");
  EXPECT_NE(r.summary["failsafes"][0]["cause"].get<std::string>().find("imu_stale"), std::string::npos);
}

TEST(Executive, FailingPlannerHoldsAndThenLands) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission, "", "{}", "{}", "{fail_after: 0}"), out.path());
  EXPECT_FALSE(r.success);
  const auto modes = modes_entered(r.summary);
  ASSERT_GE(modes.size(), 2u) << r.summary["failsafes"].dump();
  EXPECT_EQ(modes[0], "hold") << r.summary["failsafes"].dump();
  EXPECT_NE(r.summary["failsafes"][0]["cause"].get<std::string>().find("planner_failing"), std::string::npos);
  EXPECT_EQ(r.summary["collisions"], 0);
}

TEST(Executive, PluginThatThrowsDuringAStepIsSurvived) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission, "", "{}", "{}", "{}", "{throw_at: 5.0}"), out.path());
  EXPECT_GT(r.summary["plugin_errors"].get<int>(), 0);
  const auto modes = modes_entered(r.summary);
  ASSERT_FALSE(modes.empty());
  EXPECT_EQ(modes[0], "hold");
  EXPECT_NE(r.summary["failsafes"][0]["cause"].get<std::string>().find("injected fault"), std::string::npos);
  bool logged = false;
  for (const auto& l : channel(out.path(), "log"))
    if (l["msg"].get<std::string>().find("control plugin 'pd' threw: injected fault") != std::string::npos) logged = true;
  EXPECT_TRUE(logged);
}

TEST(Executive, OdometryJumpIsRejectedAndHolds) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission, "", "{}", "{jump_at: 5.0}"), out.path());
  EXPECT_GT(r.summary["odometry_rejected"].get<int>(), 0);
  const auto modes = modes_entered(r.summary);
  ASSERT_FALSE(modes.empty());
  EXPECT_EQ(modes[0], "hold");
}

// A slot's log lines are written where the loop takes the call's result (just
// before its odometry record), not whenever its thread got to them: the
// recording does not depend on thread timing.
TEST(Executive, OdometryLogLinesLandWithTheirResult) {
  TempDir out;
  fly(testbed_pipeline(kHopMission, "", "{}", "{log_scans: true}"), out.path());
  std::vector<Json> lines;
  std::ifstream in(out.path() + "/flight.jsonl");
  for (std::string l; std::getline(in, l);) lines.push_back(Json::parse(l));
  int logged = 0;
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    if (lines[i]["ch"] != "log" || lines[i]["source"] != "odometry/truth_echo") continue;
    ++logged;
    const Json& next = lines[i + 1];
    ASSERT_EQ(next["ch"], "odometry") << "line " << i + 2 << " follows the sweep's log line";
    EXPECT_NEAR(next["delivered"].get<double>(), lines[i]["t"].get<double>() + 0.02, 1e-6);  // the slot's latency
  }
  EXPECT_GT(logged, 50);
}

TEST(Executive, ConfigureThatThrowsAbortsBringUp) {
  TempDir out;
  std::string yaml = testbed_pipeline(kHopMission);
  yaml.replace(yaml.find("planning: {plugin: straight_line, latency: 0.1, params: {}}"),
               std::string("planning: {plugin: straight_line, latency: 0.1, params: {}}").size(),
               "planning: {plugin: configure_throws}");
  try {
    fly(yaml, out.path(), std::string(KESTREL_BROKEN_DIR) + "/configure_throws");
    FAIL() << "flew half-configured";
  } catch (const BringUpError& e) {
    EXPECT_STREQ(e.what(), "configure of planning plugin 'configure_throws' failed: configure failed on purpose");
  }
}

TEST(Executive, MissionTimeoutFailsTheRun) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline("    - {type: goto, position: [50, 0, 1.5], timeout: 5}\n"), out.path());
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("timeout before reaching the goal"), std::string::npos) << r.failure;
}

TEST(Executive, KilledRunLeavesReadableLogLackingAtMostOneSecond) {
  TempDir d, out;
  const std::string cfg = d.write("p.yaml", testbed_pipeline("    - {type: takeoff}\n    - {type: hover, duration: 60}\n"));
  const pid_t pid = spawn_realtime_run(cfg, out.path());
  // Synchronised on the log, not on a sleep: kill once the recording has
  // reached 4 s of flight (simulated time is wall time here).
  auto recorded_until = [&] {
    double last = -1;
    std::ifstream in(out.path() + "/flight.jsonl");
    for (std::string l; std::getline(in, l);) {
      try {
        last = std::max(last, Json::parse(l)["t"].get<double>());
      } catch (const std::exception&) {
      }
    }
    return last;
  };
  for (int i = 0; i < 300 && recorded_until() < 4.0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double before_kill = recorded_until();
  ASSERT_GE(before_kill, 4.0) << "the run never got 4 s into its flight";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  std::ifstream in(out.path() + "/flight.jsonl");
  double last_t = -1;
  int lines = 0, broken = 0;
  for (std::string l; std::getline(in, l); ++lines) {
    try {
      last_t = std::max(last_t, Json::parse(l)["t"].get<double>());
    } catch (const std::exception&) {
      ++broken;  // only a torn last line may fail to parse
    }
  }
  EXPECT_LE(broken, 1);
  EXPECT_GT(lines, 100);
  // Nothing flushed before the kill is lost.
  EXPECT_GE(last_t, before_kill) << "recording ends at " << last_t;
}

// issue 24: rates.scan and rates.imu were validated and documented, never
// read. The executive measures what the hardware delivers and warns once
// when the config is off by more than 10 %; the summary has both.
TEST(Executive, SensorRatesOffTheConfigAreWarnedAndReported) {
  TempDir out;
  const RunResult r = fly(testbed_pipeline(kHopMission, "rates: {imu: 200}\n"), out.path());
  const Json& rates = r.summary["sensor_rates_hz"];
  EXPECT_DOUBLE_EQ(rates["imu"]["configured"].get<double>(), 200.0);
  const double imu = rates["imu"]["measured"].get<double>(), scan = rates["scan"]["measured"].get<double>();
  EXPECT_GT(imu, 0.0);
  EXPECT_NEAR(scan, rates["scan"]["configured"].get<double>(), 0.1 * scan) << "the scan rate matches: no warning for it";
  int imu_warnings = 0, scan_warnings = 0;
  for (const Json& l : channel(out.path(), "log")) {
    const std::string m = l.value("msg", "");
    imu_warnings += m.find("rates.imu is 200 Hz but the hardware delivers") != std::string::npos;
    scan_warnings += m.find("rates.scan") != std::string::npos;
  }
  EXPECT_EQ(imu_warnings, 1) << "measured " << imu << " Hz";
  EXPECT_EQ(scan_warnings, 0);
}

// issue 24: SIGTERM (or SIGINT) in the air lands, then the executive exits
// by itself with the summary written; before, it died at once in the air.
// Issue 25: it exits with its own status (4), and a second signal while it
// lands (an impatient Ctrl-C) is logged and changes nothing.
TEST(Executive, StopSignalInTheAirLandsThenExitsWithTheSummary) {
  TempDir d, out;
  const std::string cfg = d.write("p.yaml", testbed_pipeline("    - {type: takeoff}\n    - {type: hover, duration: 60}\n"));
  const pid_t pid = spawn_realtime_run(cfg, out.path());
  // Wait until the recording shows the vehicle up (simulated time is wall time here).
  auto airborne = [&] {
    std::ifstream in(out.path() + "/flight.jsonl");
    for (std::string l; std::getline(in, l);) {
      try {
        const Json j = Json::parse(l);
        if (j.value("ch", "") == "state" && j["p"][2].get<double>() > 1.0) return true;
      } catch (const std::exception&) {
      }
    }
    return false;
  };
  for (int i = 0; i < 200 && !airborne(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(airborne()) << "never took off";
  ::kill(pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGINT);  // the second: ignored, the landing goes on
  int status = 0;
  for (int i = 0; i < 600 && ::waitpid(pid, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (!WIFEXITED(status)) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "still running 60 s after SIGTERM, or killed by it";
  }
  std::ifstream sin(out.path() + "/summary.json");
  ASSERT_TRUE(sin) << "no summary.json";
  const Json s = Json::parse(sin);
  bool land = false, disarm = false;
  for (const Json& e : s["failsafes"]) {
    if (e.value("to", "") == "land" && e.value("cause", "").find("SIGTERM") != std::string::npos) land = true;
    if (e.value("to", "") == "disarm") disarm = true;
  }
  EXPECT_TRUE(land) << s["failsafes"].dump();
  EXPECT_TRUE(disarm) << "landed and disarmed before exiting: " << s["failsafes"].dump();
  EXPECT_EQ(s.value("collisions", -1), 0);
  EXPECT_EQ(WEXITSTATUS(status), kExitStopped);
  EXPECT_EQ(s.value("stopped_by_signal", ""), "SIGTERM");
  EXPECT_EQ(s.value("stop_signals", 0), 2);
  EXPECT_EQ(s.value("loop_json_records", -1), 0);  // under --realtime too
  bool ignored = false;
  for (const Json& l : channel(out.path(), "log"))
    ignored = ignored || l.value("msg", "").find("ignored: the landing goes on") != std::string::npos;
  EXPECT_TRUE(ignored) << "the second signal is logged";
}

// The deployment executive: on the wall clock, the summary carries the
// control loop's period jitter and the scan-to-command latency (no bound is
// asserted on them: this machine is shared; `kestrel run --realtime` reports them).
TEST(Executive, RealtimeRunReportsJitterAndLatency) {
  TempDir d, out;
  const PipelineConfig cfg = load_pipeline(
      d.write("p.yaml", testbed_pipeline("    - {type: takeoff}\n    - {type: hover, duration: 1}\n    - {type: land}\n")),
      registry());
  RunOptions o;
  o.out_dir = out.path();
  o.progress = false;
  o.realtime = true;
  const RunResult r = run_pipeline(cfg, registry(), o);
  const Json& s = r.summary;
  ASSERT_TRUE(s.contains("control_jitter_us")) << s.dump(1);
  ASSERT_TRUE(s.contains("scan_to_command_ms")) << s.dump(1);
  for (const char* k : {"median", "p99", "max"}) {
    const double j = s["control_jitter_us"][k], l = s["scan_to_command_ms"][k];
    EXPECT_TRUE(std::isfinite(j) && j >= 0) << k;
    EXPECT_TRUE(std::isfinite(l) && l >= 0) << k;
  }
  EXPECT_LE(s["control_jitter_us"]["median"].get<double>(), s["control_jitter_us"]["max"].get<double>());
  // It measures every control period (issue 24: the check above alone could
  // not fail): one sample per 50 Hz tick of the flight, bar the first.
  const double ticks = s["wall_time_s"].get<double>() * 50.0;
  EXPECT_GT(s["control_jitter_us"]["count"].get<double>(), 0.8 * s["mission_time_s"].get<double>() * 50.0);
  EXPECT_LT(s["control_jitter_us"]["count"].get<double>(), ticks + 50.0);
  EXPECT_TRUE(s["realtime"].get<bool>());
  // Real time: the wall clock ran about as long as the flight.
  EXPECT_GT(s["wall_time_s"].get<double>(), 0.8 * s["mission_time_s"].get<double>());
}

// Operator commands while the supervisor holds: "land" lands at once, a goal
// is refused with the reason (the supervisor, not the operator, has the vehicle).
TEST(Executive, OperatorLandInAFailsafeHoldLandsAndAGoalIsRefused) {
  struct HoldWatcher final : FlightObserver {
    OperatorCommands* q = nullptr;
    bool sent = false;
    std::vector<std::string> replies;
    void on_waypoint(double, const Waypoint&, const std::string&, const std::string& mode) override {
      if (sent || mode != "hold") return;
      sent = true;
      OperatorCommand goal;
      goal.position = Vec3(1, 1, 1.5);
      q->push(goal);
      OperatorCommand land;
      land.kind = OperatorCommand::Land;
      q->push(land);
    }
    void on_event(double, LogLevel, const std::string& source, const std::string& msg) override {
      if (source == "operator") replies.push_back(msg);
    }
  };
  TempDir d, out;
  const PipelineConfig cfg = load_pipeline(
      d.write("p.yaml", testbed_pipeline(kHopMission, "", "{}", "{}", "{fail_after: 0}")), registry());
  OperatorCommands q;
  HoldWatcher w;
  w.q = &q;
  RunOptions o;
  o.out_dir = out.path();
  o.progress = false;
  o.observers = {&w};
  o.commands = &q;
  const RunResult r = run_pipeline(cfg, registry(), o);
  ASSERT_TRUE(w.sent);
  const auto modes = modes_entered(r.summary);
  ASSERT_GE(modes.size(), 2u) << r.summary["failsafes"].dump();
  EXPECT_EQ(modes[0], "hold");
  EXPECT_EQ(modes[1], "land");
  EXPECT_NE(r.summary["failsafes"][1]["cause"].get<std::string>().find("operator: land"), std::string::npos)
      << r.summary["failsafes"].dump();
  // Landed well before the hold would have escalated by itself (hold_timeout 3 s).
  EXPECT_LT(r.summary["failsafes"][1]["t"].get<double>() - r.summary["failsafes"][0]["t"].get<double>(), 1.0);
  ASSERT_EQ(w.replies.size(), 2u);
  EXPECT_NE(w.replies[0].find("goal rejected: the supervisor is in hold"), std::string::npos) << w.replies[0];
  EXPECT_NE(w.replies[1].find("land"), std::string::npos) << w.replies[1];
  EXPECT_EQ(r.summary["collisions"], 0);
}
