#pragma once
// The per-slot conformance suite (issue 28): what every plugin of a slot must
// do to honour that slot's contract (kestrel/slots/*.hpp), as cases that run
// against any plugin by name. One implementation of each case, two front
// ends: the GoogleTest runner `kestrel-conformance` (CMake:
// kestrel_add_conformance_test(PLUGIN SLOT)) and `kestrel plugins --check
// NAME`, which runs the quick cases against an installed plugin.
//
// Each case checks one contract point and is named after it,
// <slot>.<subject>.<promise> (the every-slot cases: plugin.<...>), e.g.
// planning.goal_in_obstacle.returns_status; a failure's message names the
// point. docs/writing-a-plugin.md lists the cases.
#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/loader.hpp"
#include "kestrel/testing/recording_context.hpp"

namespace kestrel::testing {

/// Which plugin to check and what it needs to be configured at all.
struct ConformanceTarget {
  std::string slot;  ///< "" : whichever slot the one plugin called `name` is in
  std::string name;
  /// Searched for the plugin (folders or library files). With
  /// `default_paths` also KESTREL_PLUGIN_PATH and the install folder, as
  /// `kestrel run` searches them.
  std::vector<std::string> plugin_paths;
  bool default_paths = false;
  /// key -> YAML text, admitted like a config's params: values for the
  /// plugin's required keys (e.g. replay's `recording`), or settings the
  /// plugin cannot run without here. Every case starts from these.
  std::vector<std::pair<std::string, std::string>> params;
  std::string world;  ///< what Context::world_file() returns (the sim hardware needs one)
  /// ../shared/real-lidar (its README) for the real-scan cases; "" : the
  /// KESTREL_REAL_LIDAR environment variable; neither: those cases skip.
  std::string real_lidar_dir;
};

enum class Verdict { Pass, Fail, Skip };
const char* to_string(Verdict v);

struct CaseResult {
  std::string point;  ///< the contract point, e.g. "planning.goal_in_obstacle.returns_status"
  Verdict verdict = Verdict::Fail;
  std::string message;  ///< why it failed or was skipped; what was measured when it passed
};

/// The plugin under test: its registry entry, parameters and fresh instances.
/// One per suite run; each case builds the instances it needs.
class ConformanceSubject {
 public:
  /// Finds the plugin. Throws PluginError (the loader's reason) when it is
  /// not there or cannot be loaded.
  explicit ConformanceSubject(ConformanceTarget target);

  const ConformanceTarget& target() const { return target_; }
  const PluginInfo& info() const { return *info_; }
  const ParamSchema& schema() const { return *info_->schema; }
  const std::string& slot() const { return info_->slot; }

  /// The schema's defaults with the target's params admitted on top. Skips
  /// the case (skip()) when a required key has no value, unless
  /// `complete` is false (for cases that only validate).
  Params params(bool complete = true) const;
  /// `key` admitted as YAML text `value` on top of `base`, the way a config
  /// file's value is (range, type, choices). Returns the validation's
  /// messages; empty when admitted (then *out holds the value).
  std::vector<std::string> admit(const Params& base, const std::string& key, const std::string& value,
                                 Params* out) const;

  /// A new, unconfigured instance (through the registry: ABI and slot checked).
  std::shared_ptr<Plugin> create() const;
  /// A new instance configured with `p` (default: params()) in a fresh
  /// context of its own that lives as long as this subject.
  template <class T>
  std::shared_ptr<T> make(const Params& p) {
    return make<T>(p, new_context());
  }
  /// The same in `ctx`, whose clock the case then drives as the executive
  /// would (now() is the time of the input being given).
  template <class T>
  std::shared_ptr<T> make(const Params& p, RecordingContext& ctx) {
    std::shared_ptr<T> t = std::dynamic_pointer_cast<T>(create());
    if (!t) throw std::logic_error("plugin '" + info_->name + "' does not implement its slot's interface");
    t->configure(p, ctx);
    return t;
  }
  template <class T>
  std::shared_ptr<T> make() {
    return make<T>(params());
  }
  /// A context like the executive's for one instance (seed 7, the target's world).
  RecordingContext& new_context();
  /// The real-lidar folder, or skip() with where it was looked for.
  std::string real_lidar_dir() const;

 private:
  ConformanceTarget target_;
  std::unique_ptr<PluginRegistry> registry_;
  const PluginInfo* info_ = nullptr;
  std::deque<RecordingContext> contexts_;
};

/// What a case calls to end itself. A case that returns normally passed.
struct CaseFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct CaseSkipped : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& why);
[[noreturn]] void skip(const std::string& why);
inline void require(bool ok, const std::string& why) {
  if (!ok) fail(why);
}

struct ConformanceCase {
  std::string point;     ///< the contract point it checks
  std::string contract;  ///< that point in one line, from the slot header
  bool quick = true;     ///< part of `kestrel plugins --check` (seconds, no data files)
  std::function<std::string(ConformanceSubject&)> run;  ///< returns what it measured ("" is fine)
};

/// The cases for a slot: the every-slot cases, then the slot's own.
/// Throws std::invalid_argument for an unknown slot.
std::vector<ConformanceCase> conformance_cases(const std::string& slot);

/// Runs one case. Never throws: an exception the plugin lets out of a call
/// the contract says never throws, or any other, is that point's failure.
CaseResult run_case(const ConformanceCase& c, ConformanceSubject& subject);

/// The same in a child process, so that a plugin that crashes (a signal) or
/// hangs (past `timeout_s`, then killed) fails that point and no other.
CaseResult run_case_isolated(const ConformanceCase& c, ConformanceSubject& subject, double timeout_s = 300.0);

}  // namespace kestrel::testing
