#pragma once
// The statistics block of `kestrel compare`: per variant, the success rate
// with its Wilson interval and medians with bootstrap intervals (failed tasks
// count as +inf); per variant against the first (the reference), per-problem
// paired differences. In compare.json, compare_statistics.csv and the table.
#include <ostream>
#include <string>
#include <vector>

#include "compare_runner.hpp"
#include "kestrel/types.hpp"

namespace kestrel::cli {

/// {"variants": [...], "paired": [...]}; infinite figures are null.
Json compare_statistics(const std::vector<CompareTask>& tasks, const std::vector<std::string>& variants);

/// Per mission and variant over the seeds flown: the success rate with its
/// Wilson interval and the median mission time (a failed mission: +inf).
/// `missions`: compare.json's "missions" rows (planner, mission, success,
/// mission_time_s).
Json mission_statistics(const Json& missions, const std::vector<std::string>& variants);

/// One row per variant and figure (and per paired figure): a table for a
/// spreadsheet. "inf" where a figure is infinite.
void write_statistics_csv(const Json& statistics, std::ostream& out);

void print_statistics(const Json& statistics, std::ostream& out);

}  // namespace kestrel::cli
