#pragma once
// The plugin ABI: every plugin library exports exactly one extern "C"
// descriptor named `kestrel_plugin_descriptor`. The loader (loader.hpp) checks
// abi_version and slot before it calls anything else in the library.
#include <cstdint>
#include <string>

#include "kestrel/context.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

/// Framework classes whose vtable and typeinfo live in libkestrel_framework,
/// so dynamic_cast works across plugins loaded with RTLD_LOCAL.
#define KESTREL_API __attribute__((visibility("default")))

/// Bumped whenever a slot interface, a message type or this descriptor changes layout.
constexpr uint32_t kAbiVersion = 5;  // 2: Mapping::write_native, PlanRequest::deterministic; 3: Odometry::register_scans, ImuSample::has_orientation/orientation_std; 4: Odometry::on_state; 5: GroundTruthSource::distance_to_geometry, Hardware::failsafe

/// Base of every slot interface. Lifecycle: configure -> activate -> (work) ...
/// -> deactivate. A configure that throws aborts bring-up: nothing flies half-configured.
/// The conformance suite (kestrel/testing/conformance.hpp) checks what every
/// plugin must do, and what each slot's must.
/// configure() takes each parameter at either end of its declared range; a
/// value that clashes with another parameter (a constraint a range cannot
/// say) is refused by std::invalid_argument naming the keys.
class KESTREL_API Plugin {
 public:
  virtual ~Plugin();

  /// Reads validated parameters; may throw std::exception with a clear message.
  virtual void configure(const Params& params, Context& ctx) = 0;
  /// Called once all slots are configured, just before the first step.
  /// Idempotent: a second call does nothing more.
  virtual void activate() {}
  /// Called once at the end of a run (also after a failsafe, and after a
  /// bring-up that failed before activate()). Idempotent.
  virtual void deactivate() {}
  /// Per-module figures for summary.json (e.g. median insert time): a JSON
  /// object, at any time after configure(), that is written and read back
  /// unchanged (no NaN or infinity: leave a figure out until it exists).
  virtual Json report() const { return Json::object(); }
};

/// Descriptor flags.
enum PluginFlags : uint32_t {
  kNone = 0,
  /// Sees the simulator's ground truth (only the ground_truth odometry may set
  /// this); the executive refuses to build it on hardware without ground truth.
  kNeedsGroundTruth = 1u << 0,
};

}  // namespace kestrel

extern "C" {
/// Plain C layout so that the loader can read it before trusting the library.
struct KestrelPluginDescriptor {
  uint32_t abi_version;
  const char* slot;         ///< "hardware", "odometry", "mapping", "estimation", "planning", "tracking", "control"
  const char* name;         ///< the plugin folder's name, e.g. "lattice"
  const char* version;      ///< semantic version, e.g. "1.0.0"
  const char* description;  ///< one line
  uint32_t flags;           ///< PluginFlags
  const kestrel::ParamSchema* (*schema)();  ///< the parameter schema (static storage)
  kestrel::Plugin* (*create)();             ///< a new, unconfigured instance; may throw
};
}

/// Exports the descriptor of a plugin library. SLOT and NAME are bare words;
/// SCHEMA_FN is a function returning kestrel::ParamSchema by value.
///   KESTREL_PLUGIN(planning, lattice, "1.0.0", "State-lattice A*", LatticePlugin, lattice_schema)
#define KESTREL_PLUGIN_IMPL(SLOT, NAME, VERSION, DESCRIPTION, CLASS, SCHEMA_FN, FLAGS)             \
  namespace {                                                                                      \
  const kestrel::ParamSchema* kestrel_plugin_schema_() {                                           \
    static const kestrel::ParamSchema s = SCHEMA_FN();                                             \
    return &s;                                                                                     \
  }                                                                                                \
  kestrel::Plugin* kestrel_plugin_create_() { return new CLASS(); }                                \
  }                                                                                                \
  extern "C" __attribute__((visibility("default"))) const KestrelPluginDescriptor                 \
      kestrel_plugin_descriptor = {kestrel::kAbiVersion, #SLOT, #NAME, VERSION, DESCRIPTION, FLAGS, \
                                   &kestrel_plugin_schema_, &kestrel_plugin_create_};

#define KESTREL_PLUGIN(SLOT, NAME, VERSION, DESCRIPTION, CLASS, SCHEMA_FN) \
  KESTREL_PLUGIN_IMPL(SLOT, NAME, VERSION, DESCRIPTION, CLASS, SCHEMA_FN, kestrel::kNone)
