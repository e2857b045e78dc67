#pragma once
// The flights of `kestrel compare`: every variant of the compared slot flown
// on every mission at every seed. Only the compared slot's section (plugin,
// params, latency) is replaced; the rest of each pipeline is the mission
// file's, and the seed draws the same world, sensor noise and wind for every
// variant, so two flights at a seed differ by the slot alone.
#include <string>
#include <vector>

#include "kestrel/compare_config.hpp"
#include "kestrel/executive.hpp"

namespace kestrel::cli {

struct Flight {
  std::string variant;
  std::string mission;  ///< the pipeline's mission name
  uint64_t seed = 0;
  RunResult result;     ///< its summary is the flight's summary.json
};

/// Loads every mission's pipeline, so that an error in the last mission
/// file shows before the first flight; throws ConfigErrors.
void check_missions(const CompareConfig& cfg, const PluginRegistry& reg);

/// Flies cfg.variants x cfg.missions x cfg.seeds (seed 1 if none), each
/// recorded under OUT/missions/<variant>/<mission file>/<seed>, and says on
/// stderr how each went. A flight stopped by SIGINT or SIGTERM ends the
/// flying: the flights so far are returned.
std::vector<Flight> fly_variants(const CompareConfig& cfg, const PluginRegistry& reg, const std::string& out);

/// compare_plots.py on OUT (a warning if it cannot run).
void make_compare_plots(const std::string& out);

}  // namespace kestrel::cli
