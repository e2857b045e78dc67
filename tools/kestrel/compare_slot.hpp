#pragma once
// The figures of a compare of one slot other than planning (issue 27): each
// flight's own figures of that slot, read from its summary.json, and their
// statistics across seeds, paired per mission and seed against the first
// variant. docs/comparisons.md, "Any slot".
#include <ostream>
#include <string>
#include <vector>

#include "compare_flights.hpp"
#include "kestrel/types.hpp"

namespace kestrel::cli {

/// One figure of a flight; smaller is better for every one.
struct SlotFigure {
  std::string key;      ///< its name in compare.csv, compare.json and the statistics
  std::string pointer;  ///< where summary.json holds it (a JSON pointer)
  std::string unit, what;
  /// A failed flight counts as +inf (as a failed task does in the planning
  /// compare); collisions are counted as they are.
  bool inf_on_failure = true;
};

/// The compared slot's figures, then the ones every slot reports
/// (collisions, mission time). Throws std::invalid_argument for planning
/// (its figures are the tasks') and unknown slots.
std::vector<SlotFigure> slot_figures(const std::string& slot);

/// A flight's row: variant, mission, seed, success, failure and every
/// figure as measured (null where the summary has none).
Json flight_row(const Flight& f, const std::vector<SlotFigure>& figures);

/// {"method", "variants": per variant over all flights, "paired": per
/// variant against the first on the (mission, seed) both flew, "per_mission":
/// the same for each mission}. Success with its Wilson interval, medians
/// with bootstrap intervals; a failed flight's figures are +inf (null in the
/// JSON), a figure a flight did not measure is left out of its sample.
Json slot_statistics(const Json& rows, const std::vector<std::string>& variants,
                     const std::vector<SlotFigure>& figures);

/// compare.csv of a slot compare: one row per flight.
void write_flights_csv(const Json& rows, const std::vector<SlotFigure>& figures, std::ostream& out);

void print_slot_statistics(const Json& statistics, const std::vector<SlotFigure>& figures, std::ostream& out);

/// The compare of cfg.slot (not planning): flies, writes OUT/compare.csv,
/// compare.json, compare_statistics.csv (and plots), prints the statistics.
int compare_slot(const CompareConfig& cfg, const PluginRegistry& reg, const std::string& out, bool plots);

}  // namespace kestrel::cli
