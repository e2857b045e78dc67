#include "kestrel/compare_config.hpp"

#include <filesystem>

#include "config_validate.hpp"
#include "suggest.hpp"

namespace fs = std::filesystem;

namespace kestrel {

const ParamSchema& compare_protocol_schema() {
  static const ParamSchema s = ParamSchema()
      .add_string("name", "compare", "name for tables and plots")
      .add_enum("slot", "planning", {"planning", "odometry", "mapping", "estimation", "tracking", "control"},
                "the slot the variants fill. planning: planners on planning problems (and missions); any other "
                "slot: the variants flown on the missions at every seed, the rest of each pipeline unchanged "
                "(the hardware slot is not compared: it is what keeps the flights the same)")
      .add_vector("seeds", {1}, "", std::nullopt, 0, 1e9, "seeds: random goals, planner randomness; each mission is flown at every seed")
      .add_double("replan_ahead", 1.0, "s", 0.05, 10, "replan from the state this far ahead on the current trajectory (ICRA protocol)")
      .add_double("budget", 1.0, "s", 0.001, 60, "time budget of each plan")
      .add_enum("charge", "wall", {"wall", "fixed"},
                "wall: a plan stops when its budget of wall-clock time is spent; fixed: planners spend a fixed "
                "amount of work per second of budget (their expansions_per_second / iterations_per_second), so "
                "the trajectories do not depend on the machine's load (the times are still measured)")
      .add_int("max_replans", 300, "", 1, 100000, "a task fails after this many replans")
      .add_double("goal_tolerance", 0.5, "m", 0.01, 5, "the goal is reached this close, at rest");
  return s;
}

const ParamSchema& compare_problem_schema() {
  static const ParamSchema s = ParamSchema()
      .add_string("name", "", "problem name").required()
      .add_string("world", "", "a world file (relative to this config); its static geometry becomes the map")
      .add_enum("generator", "none", {"none", "city", "cluttered_hall", "pillar_forest", "rooms", "rubble", "forest_yard", "tunnel", "smoke_hall"},
                "or a generated map: city is the ICRA 2021 protocol's outdoor map with buildings")
      .add_vector("size", {128, 128, 10}, "m", 3, 1, 1000, "generated map size")
      .add_double("density", 0.3, "", 0, 1, "generated clutter / building density")
      .add_double("resolution", 0.25, "m", 0.05, 2, "obstacle voxel size")
      .add_vector("start", {0, 0, 2}, "m", 3, std::nullopt, std::nullopt, "start position (at rest)")
      .add_bool("start_at_centre", false, "start at the map's centre at `goal_height` (ICRA protocol)")
      .add_int("random_goals", 0, "", 0, 100000, "this many random free goals per seed")
      .add_double("goal_height", 2.0, "m", 0, 100, "height of random goals (and of a centred start)")
      .add_double("goal_clearance", 2.0, "m", 0, 20, "random goals and starts keep this distance from obstacles")
      .add_vector("goal", {0, 0, 0}, "m", 3, std::nullopt, std::nullopt, "one fixed goal (when random_goals is 0)");
  return s;
}

namespace {

// The variants: `variants:` for any slot, `planners:` (its older name) for the
// planning slot. Each is a slot section of the compared slot, so a plugin of
// another slot is refused by the registry's lookup, which names the slot it has.
void read_variants(const TreeNode& root, const std::string& slot, const PluginRegistry& reg,
                   std::vector<SlotVariant>* out, std::vector<ConfigIssue>& issues) {
  const TreeNode* planners = root.child("planners");
  const TreeNode* variants = root.child("variants");
  if (planners && variants) {
    issues.push_back({variants->key_loc, "give the variants once: 'variants:' or 'planners:' (its name for the "
                                       "planning slot), not both"});
    return;
  }
  if (planners && slot != "planning") {
    issues.push_back({planners->key_loc, "'planners:' are planning variants, but this compare's slot is '" + slot +
                                           "': list its variants under 'variants:'"});
    return;
  }
  const TreeNode* v = planners ? planners : variants;
  const std::string key = planners ? "planners" : "variants";
  if (!v || !v->is_map || v->order.empty()) {
    issues.push_back({v ? v->loc() : root.loc(), "'" + key + "': expected a map of label: {plugin: ..., params: ...}"});
    return;
  }
  for (const auto& label : v->order) {
    SlotVariant sv;
    sv.label = label;
    if (read_slot_section(slot, v->children.at(label), reg, &sv.slot, issues)) out->push_back(sv);
  }
}

}  // namespace

CompareConfig load_compare(const std::string& path, const PluginRegistry& reg) {
  std::vector<ConfigIssue> issues;
  TreeNode root = load_tree(path, issues);
  if (!issues.empty() && root.children.empty()) throw ConfigErrors(issues);
  CompareConfig c;
  c.file = fs::weakly_canonical(fs::absolute(path)).string();
  c.dir = fs::path(c.file).parent_path().string();
  TreeNode head = root;
  for (const char* k : {"planners", "variants", "problems", "missions"}) {
    head.children.erase(k);
    head.order.erase(std::remove(head.order.begin(), head.order.end(), k), head.order.end());
  }
  c.protocol = validate_map(&head, compare_protocol_schema(), "compare config", root.loc(), issues);
  c.name = c.protocol.get_string("name");
  c.slot = c.protocol.get_string("slot");
  for (double s : c.protocol.get_vector("seeds")) c.seeds.push_back(static_cast<uint64_t>(s));
  read_variants(root, c.slot, reg, &c.variants, issues);
  if (const TreeNode* pr = root.child("problems")) {
    if (!pr->yaml.IsSequence()) issues.push_back({pr->loc(), "'problems': expected a list of problems"});
    else
      for (const YAML::Node& e : pr->yaml) {
        TreeNode tn = element_node(e, pr->file);
        PlanningProblem p;
        p.loc = tn.loc();
        p.params = validate_map(&tn, compare_problem_schema(), "compare problem", tn.loc(), issues);
        const bool has_world = !p.params.get_string("world").empty();
        const bool has_gen = p.params.get_string("generator") != "none";
        if (has_world == has_gen)
          issues.push_back({tn.loc(), "compare problem: give exactly one of 'world' and 'generator'"});
        if (has_world) {
          const fs::path w = fs::path(pr->file).parent_path() / p.params.get_string("world");
          if (!fs::exists(w)) issues.push_back({tn.child("world")->loc(), "world file '" + w.string() + "' does not exist"});
          p.params.set("world", w.lexically_normal().string());
        }
        c.problems.push_back(std::move(p));
      }
  }
  if (const TreeNode* m = root.child("missions")) {
    if (!m->yaml.IsSequence()) issues.push_back({m->loc(), "'missions': expected a list of pipeline files"});
    else
      for (const YAML::Node& e : m->yaml) {
        const fs::path f = fs::path(m->file).parent_path() / e.as<std::string>("");
        if (!fs::exists(f)) issues.push_back({mark_loc(m->file, e.Mark()), "mission file '" + f.string() + "' does not exist"});
        c.missions.push_back(f.lexically_normal().string());
      }
  }
  if (c.slot != "planning") {
    // Planning problems exercise a planner alone; the other slots need flights.
    if (const TreeNode* pr = root.child("problems"))
      issues.push_back({pr->key_loc, "'problems:' are planning problems; a compare of the " + c.slot +
                                       " slot flies its variants on 'missions:' only"});
    if (c.missions.empty())
      issues.push_back({root.loc(), "a compare of the " + c.slot + " slot needs 'missions:' (pipeline files)"});
  } else if (c.problems.empty() && c.missions.empty()) {
    issues.push_back({root.loc(), "a compare config needs 'problems:' or 'missions:' (or both)"});
  }
  if (!issues.empty()) throw ConfigErrors(issues);
  return c;
}

}  // namespace kestrel
