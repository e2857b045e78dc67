// The plugin under test and the running of one case (conformance.hpp).
#include <cstdlib>
#include <filesystem>

#include "config_validate.hpp"
#include "kestrel/testing/conformance.hpp"
#include "scenes.hpp"

namespace kestrel::testing {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "FAIL";
    case Verdict::Skip: return "skip";
  }
  return "?";
}

void fail(const std::string& why) { throw CaseFailed(why); }
void skip(const std::string& why) { throw CaseSkipped(why); }

namespace {

// The one plugin called `name`, in any slot; ambiguity is the caller's to resolve.
const PluginInfo& find_any_slot(const PluginRegistry& reg, const std::string& name) {
  const PluginInfo* found = nullptr;
  for (const auto& p : reg.plugins()) {
    if (p.name != name) continue;
    if (found && found->slot != p.slot)
      throw PluginError("two plugins are called '" + name + "' (slots " + found->slot + " and " + p.slot +
                        "): name the slot");
    if (!found) found = &p;
  }
  if (!found) {
    std::string have, paths;
    for (const auto& p : reg.plugins()) have += (have.empty() ? "" : ", ") + p.slot + "/" + p.name;
    for (const auto& p : reg.search_paths()) paths += (paths.empty() ? "" : ", ") + p;
    for (const auto& pr : reg.problems()) have += "; could not use " + pr.library + ": " + pr.message;
    throw PluginError("no plugin called '" + name + "' in any slot (found: " + (have.empty() ? "none" : have) +
                      "; searched: " + paths + ")");
  }
  return reg.find(found->slot, name);
}

}  // namespace

ConformanceSubject::ConformanceSubject(ConformanceTarget target) : target_(std::move(target)) {
  registry_ = std::make_unique<PluginRegistry>(target_.plugin_paths, target_.default_paths);
  info_ = target_.slot.empty() ? &find_any_slot(*registry_, target_.name) : &registry_->find(target_.slot, target_.name);
}

std::vector<std::string> ConformanceSubject::admit(const Params& base, const std::string& key,
                                                   const std::string& value, Params* out) const {
  // The config reader's own path: a one-key YAML map validated against the
  // schema, so what is refused here is what a pipeline file would refuse.
  YAML::Node doc;
  try {
    doc = YAML::Load(key + ": " + value);
  } catch (const YAML::Exception& e) {
    return {"'" + key + "': not YAML: " + e.what()};
  }
  const TreeNode node = element_node(doc, "<conformance>");
  std::vector<ConfigIssue> issues;
  const Params admitted = validate_map(&node, schema(), info_->slot + " plugin '" + info_->name + "'", {}, issues);
  std::vector<std::string> messages;
  for (const auto& i : issues)
    if (i.message.find("missing required key") == std::string::npos) messages.push_back(i.message);
  if (messages.empty() && out) {
    *out = base;
    out->set(key, admitted.values().at(key));
  }
  return messages;
}

Params ConformanceSubject::params(bool complete) const {
  Params p = Params::defaults(schema());
  for (const auto& [k, v] : target_.params) {
    const std::vector<std::string> m = admit(p, k, v, &p);
    if (!m.empty()) throw std::invalid_argument("the suite's own value for '" + k + "' is refused: " + m.front());
  }
  for (const auto& s : schema().specs())
    if (complete && s.required && !p.has(s.name))
      skip("'" + s.name + "' is required and the suite was given no value for it (" + s.doc +
           "): kestrel_add_conformance_test(... PARAMS " + s.name + "=VALUE), --param " + s.name + "=VALUE");
  return p;
}

std::shared_ptr<Plugin> ConformanceSubject::create() const { return registry_->create_plugin(info_->slot, info_->name); }

RecordingContext& ConformanceSubject::new_context() {
  static const scenes::RestingTruth truth;
  RecordingContext& c = contexts_.emplace_back(7);
  c.world = target_.world;
  // What the executive gives a kNeedsGroundTruth plugin in simulation.
  if (info_->flags & kNeedsGroundTruth) c.truth = &truth;
  return c;
}

std::string ConformanceSubject::real_lidar_dir() const {
  std::string dir = target_.real_lidar_dir;
  if (dir.empty()) {
    const char* env = std::getenv("KESTREL_REAL_LIDAR");
    if (env) dir = env;
  }
  if (dir.empty() || !std::filesystem::is_directory(dir))
    skip("real LiDAR data not found (" + (dir.empty() ? std::string("set KESTREL_REAL_LIDAR") : dir) +
         "): ../shared/real-lidar, licensed for non-commercial use, is not shipped with Kestrel");
  return dir;
}

CaseResult run_case(const ConformanceCase& c, ConformanceSubject& subject) {
  CaseResult r{c.point, Verdict::Pass, ""};
  try {
    r.message = c.run(subject);
  } catch (const CaseSkipped& e) {
    r.verdict = Verdict::Skip;
    r.message = e.what();
  } catch (const CaseFailed& e) {
    r.verdict = Verdict::Fail;
    r.message = e.what();
  } catch (const std::exception& e) {
    r.verdict = Verdict::Fail;
    r.message = std::string("unexpected exception: ") + e.what();
  } catch (...) {
    r.verdict = Verdict::Fail;
    r.message = "unexpected exception of a type not derived from std::exception";
  }
  return r;
}

}  // namespace kestrel::testing
