// The writer of OMPL's benchmark log format (tools/kestrel/ompl_benchmark_log.hpp).
// That Debian's ompl_benchmark_statistics reads what `kestrel compare` writes
// is tests/compare/check_ompl_log.py's job; here: the layout and the refusals.
#include "ompl_benchmark_log.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>

using namespace kestrel::cli;

namespace {

OmplExperiment experiment() {
  OmplExperiment e;
  e.name = "demo.problem";
  e.version = "Kestrel version 0.1.0";
  e.parameters = {{{"replan_ahead", "REAL"}, "1"}};
  e.host = "node1";
  e.start_time = "2026-01-02T03:04:05";
  e.setup = "a setup";
  e.cpu_info = "2 x CPU\n";
  e.seed = "1,2";
  e.time_limit_s = 0.5;
  e.total_time_s = 2;
  e.runs_per_planner = 2;
  e.enums = {ompl_status_enum()};
  OmplPlanner p;
  p.name = "lattice_uniform";
  p.common = {{"plugin", "lattice"}, {"v_max", "4"}};
  p.properties = {{"time", "REAL"}, {"solved", "BOOLEAN"}, {"status", "ENUM"}, {"solution length", "REAL"}};
  p.runs = {{"0.25", "1", "6", "12.5"}, {"1", "0", "4", ""}};
  e.planners = {p};
  return e;
}

std::string text(const OmplExperiment& e) {
  std::ostringstream os;
  write_ompl_benchmark_log(os, e);
  return os.str();
}

}  // namespace

TEST(OmplBenchmarkLog, LayoutOfSaveResultsToStream) {
  const std::string expected =
      "Kestrel version 0.1.0\n"
      "Experiment demo.problem\n"
      "1 experiment properties\n"
      "replan_ahead REAL = 1\n"
      "Running on node1\n"
      "Starting at 2026-01-02T03:04:05\n"
      "<<<|\na setup\n|>>>\n"
      "<<<|\n2 x CPU\n|>>>\n"
      "1,2 is the random seed\n"
      "0.5 seconds per run\n"
      "0 MB per run\n"
      "2 runs per planner\n"
      "2 seconds spent to collect the data\n"
      "1 enum type\n"
      "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|Approximate solution|"
      "Exact solution|Crash|Abort|Infeasible\n"
      "1 planners\n"
      "lattice_uniform\n"
      "2 common properties\n"
      "plugin = lattice\n"
      "v_max = 4\n"
      "4 properties for each run\n"
      "time REAL\n"
      "solved BOOLEAN\n"
      "status ENUM\n"
      "solution length REAL\n"
      "2 runs\n"
      "0.25; 1; 6; 12.5; \n"
      "1; 0; 4; ; \n"  // an unsolved run: its solution length not measured
      ".\n";
  EXPECT_EQ(text(experiment()), expected);
}

TEST(OmplBenchmarkLog, StatusEnumIsOmplsPlannerStatus) {
  const OmplEnum e = ompl_status_enum();
  ASSERT_EQ(e.values.size(), 10u);
  EXPECT_EQ(e.values[static_cast<int>(OmplStatus::ExactSolution)], "Exact solution");
  EXPECT_EQ(e.values[static_cast<int>(OmplStatus::Timeout)], "Timeout");
  EXPECT_EQ(e.values[static_cast<int>(OmplStatus::Infeasible)], "Infeasible");
}

TEST(OmplBenchmarkLog, RealValues) {
  EXPECT_EQ(ompl_real(0.1), "0.10000000000000001");  // round trip
  EXPECT_EQ(ompl_real(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(ompl_real(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(OmplBenchmarkLog, RefusesWhatWouldBreakTheFormat) {
  auto refused = [](OmplExperiment e, const std::string& why) {
    try {
      text(e);
    } catch (const std::invalid_argument& ex) {
      EXPECT_NE(std::string(ex.what()).find(why), std::string::npos) << ex.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << why;
  };
  OmplExperiment e = experiment();
  e.name = "two words";
  refused(e, "one word");
  e = experiment();
  e.planners[0].runs[1].pop_back();
  refused(e, "run 1 has 3 values for 4 properties");
  e = experiment();
  e.planners[0].runs[0][0] = "1; 2";
  refused(e, "run separator");
  e = experiment();
  e.planners[0].name = "two\nlines";
  refused(e, "line break");
  e = experiment();
  e.planners[0].properties[0].type = "";
  refused(e, "one-word type");
  e = experiment();
  e.planners.clear();
  refused(e, "no planners");
}
