#pragma once
// `kestrel compare` in OMPL's benchmark log format (ompl_benchmark_log.hpp):
// one experiment per planning problem, one planner per compared variant,
// one run per task (seed x goal). docs/comparisons.md lists the properties.
#include <string>
#include <vector>

#include "compare_runner.hpp"
#include "kestrel/compare_config.hpp"

namespace kestrel::cli {

struct CompareProblemInfo {
  std::string name, description;
  std::string start_time;    ///< ISO 8601, UTC
  double seconds = 0;        ///< wall time the problem's tasks took
};

/// Writes DIR/<problem>.log for every problem; returns the files written.
std::vector<std::string> write_compare_ompl_logs(const std::string& dir, const CompareConfig& cfg,
                                                 const ProtocolSettings& protocol,
                                                 const std::vector<CompareProblemInfo>& problems,
                                                 const std::vector<CompareTask>& tasks);

/// The OMPL status of a task (ompl_benchmark_log.hpp's OmplStatus).
int ompl_status_of(const TaskResult& r);

/// Now, as ISO 8601 in UTC (the log's "Starting at").
std::string iso8601_utc_now();

}  // namespace kestrel::cli
