#pragma once
// OMPL's benchmark log: the text format of ompl::tools::Benchmark's
// saveResultsToStream (OMPL 1.5), which ompl_benchmark_statistics (Debian's
// ompl-demos) turns into the SQLite database that Planner Arena shows.
// One log is one experiment (one problem): its planners, each with its
// common properties (the configuration) and one row of properties per run.
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace kestrel::cli {

/// A run property or experiment property: a name (spaces allowed; the
/// database column joins the words with '_') and a type, one of
/// BOOLEAN, INTEGER, REAL, ENUM or VARCHAR(n)/TEXT.
struct OmplProperty {
  std::string name, type;
};

struct OmplPlanner {
  std::string name;
  std::vector<std::pair<std::string, std::string>> common;  ///< "key = value" lines
  std::vector<OmplProperty> properties;                     ///< the columns of runs
  /// One entry per run, one value per property in the same order; an empty
  /// value is "not measured" (a database NULL), as OMPL writes the solution
  /// properties of an unsolved run.
  std::vector<std::vector<std::string>> runs;
};

/// An enum type: its values' descriptions, by value 0, 1, ...
struct OmplEnum {
  std::string name;
  std::vector<std::string> values;
};

struct OmplExperiment {
  std::string name;  ///< one word (the parser keeps the line's last token)
  std::string version = "Kestrel version 0";  ///< "<library> version <v>", the first line
  std::vector<std::pair<OmplProperty, std::string>> parameters;  ///< experiment properties
  std::string host, start_time;  ///< ISO 8601
  std::string setup, cpu_info;   ///< free text
  std::string seed;              ///< one token
  double time_limit_s = 0, memory_limit_mb = 0, total_time_s = 0;
  int runs_per_planner = 0;
  std::vector<OmplEnum> enums;
  std::vector<OmplPlanner> planners;
};

/// Writes the log. Throws std::invalid_argument naming the field when a name
/// or value would break the format (a newline, a "; " inside a value, a
/// run with the wrong number of values, a multi-word experiment name).
void write_ompl_benchmark_log(std::ostream& out, const OmplExperiment& e);

/// OMPL's ompl::base::PlannerStatus values, in its order: the "status" enum,
/// so that Kestrel's runs and OMPL's own share one database.
enum class OmplStatus {
  Unknown, InvalidStart, InvalidGoal, UnrecognizedGoalType, Timeout, ApproximateSolution, ExactSolution,
  Crash, Abort, Infeasible
};
OmplEnum ompl_status_enum();

/// A REAL value as OMPL writes it: round-trip precision; inf and nan as
/// "inf" and "nan" (the database stores both as NULL).
std::string ompl_real(double v);

}  // namespace kestrel::cli
