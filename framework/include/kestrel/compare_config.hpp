#pragma once
// `kestrel compare` configuration: the variants of one slot (label -> slot
// section). For the planning slot: planners x planning problems (start and
// goals in a map) x seeds, plus optional full missions flown per planner and
// seed. For any other slot: the variants flown on the missions at every seed,
// the rest of each pipeline unchanged. Validated like a pipeline: every error
// as FILE:LINE:COL with a suggestion.
#include <map>
#include <string>
#include <vector>

#include "kestrel/config.hpp"

namespace kestrel {

struct SlotVariant {
  std::string label;
  SlotConfig slot;  ///< plugin, params, latency
};

struct PlanningProblem {
  Params params;  ///< keys of compare_problem_schema()
  SourceLoc loc;
};

struct CompareConfig {
  std::string file, dir, name;
  std::string slot = "planning";     ///< the slot the variants fill
  std::vector<SlotVariant> variants;  ///< `planners:` or `variants:`, in the file's order (the first is the reference)
  std::vector<PlanningProblem> problems;
  std::vector<std::string> missions;  ///< pipeline files (resolved)
  std::vector<uint64_t> seeds;
  Params protocol;  ///< keys of compare_protocol_schema()
};

CompareConfig load_compare(const std::string& path, const PluginRegistry& registry);
const ParamSchema& compare_protocol_schema();
const ParamSchema& compare_problem_schema();

}  // namespace kestrel
