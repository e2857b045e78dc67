#include "kestrel/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "config_validate.hpp"
#include "suggest.hpp"
#include "yaml_tree.hpp"

namespace fs = std::filesystem;

namespace kestrel {

std::string ConfigIssue::format() const {
  std::ostringstream os;
  os << (loc.file.empty() ? "<config>" : loc.file);
  if (loc.line > 0) os << ":" << loc.line << ":" << loc.col;
  os << ": error: " << message;
  return os.str();
}

namespace {
std::string join_issues(const std::vector<ConfigIssue>& v) {
  std::string s;
  for (const auto& i : v) s += i.format() + "\n";
  return s;
}
}  // namespace

ConfigErrors::ConfigErrors(std::vector<ConfigIssue> i) : std::runtime_error(join_issues(i)), issues(std::move(i)) {}

namespace {

std::string names_of(const ParamSchema& s) {
  std::string out;
  for (const auto& p : s.specs()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

std::string range_text(const ParamSpec& s) {
  std::ostringstream os;
  os << "[";
  if (s.min) os << *s.min; else os << "-inf";
  os << ", ";
  if (s.max) os << *s.max; else os << "inf";
  os << "]";
  return os.str();
}

// Checks one number against a spec's range; "" when fine.
std::string check_range(const ParamSpec& s, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  if ((s.min && v < *s.min) || (s.max && v > *s.max)) {
    std::ostringstream os;
    os << "value " << v << " is out of range " << range_text(s) << (s.unit.empty() ? "" : " " + s.unit);
    return os.str();
  }
  return "";
}

bool parse_double(const YAML::Node& n, double* out) {
  if (!n.IsScalar()) return false;
  try {
    *out = n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

// Converts one YAML value to the spec's type; pushes an issue and returns false on error.
bool convert(const ParamSpec& s, const TreeNode& t, const std::string& where, ParamValue* out,
             std::vector<ConfigIssue>& issues) {
  const YAML::Node& n = t.yaml;
  const std::string key = where + s.name;
  auto fail = [&](const std::string& m) {
    issues.push_back({t.loc(), "'" + key + "': " + m});
    return false;
  };
  switch (s.type) {
    case ParamType::Bool: {
      if (!n.IsScalar()) return fail("expected a bool (true/false)");
      try {
        *out = n.as<bool>();
      } catch (const YAML::Exception&) {
        return fail("expected a bool (true/false), got '" + n.Scalar() + "'");
      }
      return true;
    }
    case ParamType::Int: {
      if (!n.IsScalar()) return fail("expected an integer");
      int64_t v = 0;
      try {
        v = n.as<int64_t>();
      } catch (const YAML::Exception&) {
        return fail("expected an integer, got '" + n.Scalar() + "'");
      }
      const std::string r = check_range(s, static_cast<double>(v));
      if (!r.empty()) return fail(r);
      *out = v;
      return true;
    }
    case ParamType::Double: {
      double v = 0;
      if (!parse_double(n, &v)) return fail("expected a number, got " + (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a structure")));
      const std::string r = check_range(s, v);
      if (!r.empty()) return fail(r);
      *out = v;
      return true;
    }
    case ParamType::String: {
      if (!n.IsScalar()) return fail("expected a string");
      *out = n.Scalar();
      return true;
    }
    case ParamType::Enum: {
      if (!n.IsScalar()) return fail("expected one of: " + [&] { std::string c; for (auto& x : s.choices) c += (c.empty() ? "" : ", ") + x; return c; }());
      const std::string v = n.Scalar();
      for (const auto& c : s.choices)
        if (c == v) {
          *out = v;
          return true;
        }
      std::string c;
      for (auto& x : s.choices) c += (c.empty() ? "" : ", ") + x;
      const std::string near = closest_match(v, s.choices);
      return fail("'" + v + "' is not one of: " + c + (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    case ParamType::Vector: {
      if (!n.IsSequence()) return fail("expected a list of numbers, like [1, 2, 3]");
      std::vector<double> v;
      for (const auto& e : n) {
        double d = 0;
        if (!parse_double(e, &d)) {
          issues.push_back({mark_loc(t.file, e.Mark()), "'" + key + "': list elements must be numbers"});
          return false;
        }
        const std::string r = check_range(s, d);
        if (!r.empty()) {
          issues.push_back({mark_loc(t.file, e.Mark()), "'" + key + "': element " + r});
          return false;
        }
        v.push_back(d);
      }
      if (s.size && v.size() != *s.size)
        return fail("expected " + std::to_string(*s.size) + " numbers, got " + std::to_string(v.size()));
      *out = v;
      return true;
    }
  }
  return fail("unsupported parameter type");
}

}  // namespace

/// Validates a map against a schema: every key must be declared. `what`
/// names the section in messages, e.g. "planning plugin 'lattice'".
Params validate_map(const TreeNode* node, const ParamSchema& schema, const std::string& what,
                    const SourceLoc& parent_loc, std::vector<ConfigIssue>& issues, const std::string& prefix) {
  Params p = Params::defaults(schema);
  if (node && !node->is_map && !node->yaml.IsNull()) {
    issues.push_back({node->loc(), what + ": expected a map of key: value"});
    return p;
  }
  std::vector<std::string> known, written;
  for (const auto& s : schema.specs()) known.push_back(s.name);
  if (node) {
    for (const auto& k : node->order) {
      const TreeNode& c = node->children.at(k);
      const ParamSpec* spec = schema.find(k);
      if (!spec) {
        const std::string near = closest_match(k, known);
        std::string m = "unknown key '" + prefix + k + "' for " + what;
        if (!near.empty()) m += "; did you mean '" + near + "'?";
        else m += known.empty() ? " (it takes no parameters)" : "; valid keys: " + names_of(schema);
        issues.push_back({c.key_loc, m});
        continue;
      }
      written.push_back(k);
      ParamValue v;
      if (convert(*spec, c, prefix, &v, issues)) p.set(k, v);
    }
  }
  for (const auto& s : schema.specs())
    if (s.required && std::find(written.begin(), written.end(), s.name) == written.end())
      issues.push_back({node ? node->loc() : parent_loc, what + ": missing required key '" + prefix + s.name + "' (" +
                                                            s.doc + ")"});
  return p;
}

namespace {

const ParamSchema& slot_section_schema() {
  static const ParamSchema s = ParamSchema()
      .add_string("plugin", "", "the plugin's name (its folder's name)").required()
      .add_double("latency", 0.0, "s", 0, 10, "compute time charged to simulated time in fixed-charge mode");
  return s;
}

}  // namespace

bool read_slot_section(const std::string& slot, const TreeNode& node, const PluginRegistry& reg, SlotConfig* out,
                       std::vector<ConfigIssue>& issues) {
  if (!node.is_map) {
    issues.push_back({node.loc(), "'" + slot + "': expected a map with 'plugin:' and 'params:'"});
    return false;
  }
  SlotConfig sc;
  sc.loc = node.loc();
  // 'params' is validated against the plugin's own schema below.
  TreeNode head = node;
  head.children.erase("params");
  head.order.erase(std::remove(head.order.begin(), head.order.end(), "params"), head.order.end());
  Params h = validate_map(&head, slot_section_schema(), "slot '" + slot + "'", node.loc(), issues);
  if (!h.has("plugin")) return false;
  sc.plugin = h.get_string("plugin");
  sc.latency = h.get_double("latency");
  const PluginInfo* info = nullptr;
  try {
    info = &reg.find(slot, sc.plugin);
  } catch (const PluginError& e) {
    issues.push_back({node.child("plugin")->loc(), e.what()});
    return false;
  }
  sc.params = validate_map(node.child("params"), *info->schema, slot + " plugin '" + sc.plugin + "'", node.loc(),
                           issues);
  *out = std::move(sc);
  return true;
}

TreeNode element_node(const YAML::Node& t, const std::string& file) {
  TreeNode tn;
  tn.file = file;
  tn.yaml = t;
  tn.key_loc = mark_loc(file, t.Mark());
  if (t.IsMap()) {
    tn.is_map = true;
    for (auto it = t.begin(); it != t.end(); ++it) {
      TreeNode c = element_node(it->second, file);
      c.key_loc = mark_loc(file, it->first.Mark());
      tn.order.push_back(it->first.Scalar());
      tn.children[it->first.Scalar()] = c;
    }
  }
  return tn;
}

namespace {

// A list of typed maps ({type: X, ...keys of X}), as mission tasks and faults
// are: each element validated against its type's schema.
template <class Item>
std::vector<Item> read_typed_list(const TreeNode* list, const std::string& what,
                                  const std::vector<std::string>& types,
                                  const ParamSchema* (*schema_of)(const std::string&),
                                  std::vector<ConfigIssue>& issues) {
  std::vector<Item> out;
  std::string type_names;
  for (const auto& t : types) type_names += (type_names.empty() ? "" : ", ") + t;
  for (const YAML::Node& e : list->yaml) {
    TreeNode tn = element_node(e, list->file);
    if (!tn.is_map || !tn.child("type") || !tn.child("type")->yaml.IsScalar()) {
      issues.push_back({tn.loc(), what + ": expected a map with 'type:' (one of " + type_names + ")"});
      continue;
    }
    const std::string type = tn.child("type")->yaml.Scalar();
    const ParamSchema* ts = schema_of(type);
    if (!ts) {
      const std::string near = closest_match(type, types);
      issues.push_back({tn.child("type")->loc(), "unknown " + what + " type '" + type + "'" +
                                                     (near.empty() ? "; types: " + type_names
                                                                   : "; did you mean '" + near + "'?")});
      continue;
    }
    tn.children.erase("type");
    tn.order.erase(std::remove(tn.order.begin(), tn.order.end(), "type"), tn.order.end());
    Item item;
    item.type = type;
    item.loc = tn.loc();
    item.params = validate_map(&tn, *ts, what + " '" + type + "'", tn.loc(), issues);
    out.push_back(std::move(item));
  }
  return out;
}

void read_mission(const TreeNode& node, PipelineConfig& cfg, std::vector<ConfigIssue>& issues) {
  TreeNode head = node;
  head.children.erase("tasks");
  head.order.erase(std::remove(head.order.begin(), head.order.end(), "tasks"), head.order.end());
  Params m = validate_map(&head, mission_schema(), "mission", node.loc(), issues);
  cfg.mission.name = m.get_string("name");
  cfg.mission.max_time = m.get_double("max_time");
  cfg.mission.goal_miss_fraction = m.get_double("goal_miss_fraction");
  cfg.mission.goal_miss_floor = m.get_double("goal_miss_floor");
  const TreeNode* tasks = node.child("tasks");
  if (!tasks || !tasks->yaml.IsSequence()) {
    issues.push_back({tasks ? tasks->loc() : node.loc(), "mission: 'tasks' must be a list of tasks"});
    return;
  }
  cfg.mission.tasks = read_typed_list<MissionTask>(tasks, "mission task", task_types(), &task_schema, issues);
}

void read_faults(const TreeNode& node, PipelineConfig& cfg, std::vector<ConfigIssue>& issues) {
  if (!node.yaml.IsSequence()) {
    issues.push_back({node.loc(), "'faults': expected a list of faults ({type: ..., at: ...})"});
    return;
  }
  cfg.faults = read_typed_list<FaultSpec>(&node, "fault", fault_types(), &fault_schema, issues);
}

}  // namespace

/// The loop runs each module every round(1 / (rate step)) ticks: a rate whose
/// period is no multiple of timing.step would silently run at another rate
/// (60 Hz on 5 ms ticks is 66.7 Hz). Each such rate is an error at its line.
static void check_rates_divide_step(const TreeNode& root, const PipelineConfig& cfg, std::vector<ConfigIssue>& issues) {
  if (!cfg.timing.has("step")) return;
  const double step = cfg.timing.get_double("step");
  const std::pair<const char*, double> looped[] = {{"estimator", cfg.rates.estimator},
                                                   {"planner", cfg.rates.planner},
                                                   {"tracker", cfg.rates.tracker},
                                                   {"controller", cfg.rates.controller}};
  for (const auto& [name, rate] : looped) {
    const double ticks = 1.0 / (rate * step);
    if (std::abs(ticks - std::round(ticks)) <= 1e-6 * ticks) continue;
    const TreeNode* rn = root.child("rates");
    const TreeNode* at = rn ? rn->child(name) : nullptr;
    std::ostringstream os;
    os << "rates." << name << ": " << rate << " Hz is a period of " << 1.0 / rate
       << " s, not a multiple of timing.step " << step << " s (it would run at "
       << 1.0 / (std::max(1.0, std::round(ticks)) * step) << " Hz)";
    issues.push_back({at ? at->loc() : root.loc(), os.str()});
  }
}

namespace {
YAML::Node to_yaml(const TreeNode& n) {
  if (!n.is_map) return n.yaml;
  YAML::Node out(YAML::NodeType::Map);
  for (const std::string& k : n.order) out[k] = to_yaml(n.children.at(k));
  return out;
}
}  // namespace

std::string merged_config_yaml(const std::string& path) {
  std::vector<ConfigIssue> issues;
  const TreeNode root = load_tree(path, issues);
  if (!issues.empty()) throw ConfigErrors(issues);
  YAML::Emitter e;
  e << to_yaml(root);
  return e.c_str();
}

PipelineConfig load_pipeline(const std::string& path, const PluginRegistry& default_registry) {
  std::vector<ConfigIssue> issues;
  TreeNode root = load_tree(path, issues);
  if (!issues.empty() && root.children.empty()) throw ConfigErrors(issues);

  PipelineConfig cfg;
  cfg.file = fs::weakly_canonical(fs::absolute(path)).string();
  cfg.dir = fs::path(cfg.file).parent_path().string();
  auto resolve = [&](const TreeNode& n) {
    const fs::path p(n.yaml.Scalar());
    return (p.is_absolute() ? p : fs::path(n.file).parent_path() / p).lexically_normal().string();
  };

  for (const auto& k : root.order) {
    if (std::find(top_level_keys().begin(), top_level_keys().end(), k) != top_level_keys().end()) continue;
    const std::string near = closest_match(k, top_level_keys());
    issues.push_back({root.children.at(k).key_loc, "unknown top-level key '" + k + "'" +
                                                       (near.empty() ? "" : "; did you mean '" + near + "'?")});
  }
  if (const TreeNode* n = root.child("seed")) {
    try {
      cfg.seed = n->yaml.as<uint64_t>();
    } catch (const YAML::Exception&) {
      issues.push_back({n->loc(), "'seed': expected a non-negative integer"});
    }
  }
  if (const TreeNode* n = root.child("world")) {
    if (!n->yaml.IsScalar()) issues.push_back({n->loc(), "'world': expected a file name"});
    else {
      cfg.world = resolve(*n);
      std::error_code ec;  // a name the system refuses (too long) is a missing file too, not an exception
      if (!fs::exists(cfg.world, ec)) issues.push_back({n->loc(), "world file '" + cfg.world + "' does not exist"});
    }
  }
  if (const TreeNode* n = root.child("plugin_paths")) {
    if (!n->yaml.IsSequence()) issues.push_back({n->loc(), "'plugin_paths': expected a list of folders"});
    else
      for (const YAML::Node& e : n->yaml) {
        TreeNode t;
        t.yaml = e;
        t.file = n->file;
        cfg.plugin_paths.push_back(resolve(t));
      }
  }
  // A config's own plugin paths are searched first.
  std::unique_ptr<PluginRegistry> own;
  if (!cfg.plugin_paths.empty()) own = std::make_unique<PluginRegistry>(cfg.plugin_paths);
  const PluginRegistry& reg = own ? *own : default_registry;

  Params rates = validate_map(root.child("rates"), rates_schema(), "rates", root.loc(), issues);
  cfg.rates = {rates.get_double("scan"), rates.get_double("imu"), rates.get_double("estimator"),
               rates.get_double("planner"), rates.get_double("tracker"), rates.get_double("controller")};
  cfg.supervisor = validate_map(root.child("supervisor"), supervisor_schema(), "supervisor", root.loc(), issues);
  cfg.recorder = validate_map(root.child("recorder"), recorder_schema(), "recorder", root.loc(), issues);
  cfg.timing = validate_map(root.child("timing"), timing_schema(), "timing", root.loc(), issues);
  cfg.scan_filter = validate_map(root.child("scan_filter"), scan_filter_schema(), "scan_filter", root.loc(), issues);
  check_rates_divide_step(root, cfg, issues);

  for (const auto& slot : slot_names()) {
    const TreeNode* n = root.child(slot);
    if (!n) {
      issues.push_back({SourceLoc{cfg.file, 1, 1}, "missing slot '" + slot + "': every pipeline names a plugin for "
                                                   "hardware, odometry, mapping, estimation, planning, tracking, control"});
      continue;
    }
    SlotConfig sc;
    if (read_slot_section(slot, *n, reg, &sc, issues)) cfg.slots[slot] = std::move(sc);
  }
  if (const TreeNode* n = root.child("lidar")) {
    SlotConfig sc;
    if (read_slot_section("hardware", *n, reg, &sc, issues)) cfg.lidar = std::move(sc);
  }
  if (const TreeNode* n = root.child("mission")) read_mission(*n, cfg, issues);
  else issues.push_back({SourceLoc{cfg.file, 1, 1}, "missing 'mission:' section (a list of tasks)"});
  if (const TreeNode* n = root.child("faults")) read_faults(*n, cfg, issues);

  std::stable_sort(issues.begin(), issues.end(), [](const ConfigIssue& a, const ConfigIssue& b) {
    if (a.loc.file != b.loc.file) return a.loc.file < b.loc.file;
    return a.loc.line < b.loc.line;
  });
  if (!issues.empty()) throw ConfigErrors(issues);
  return cfg;
}

}  // namespace kestrel
