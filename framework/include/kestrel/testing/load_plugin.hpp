#pragma once
// Plugin tests get their plugin the way the executive does, through the loader,
// so they also pass its checks (ABI version, slot, RTLD_NOW, the library kept
// loaded while an object from it lives) instead of opening it by hand.
#include <memory>
#include <string>

#include "kestrel/loader.hpp"

// kestrel_add_gtest defines it: the folder this build writes its plugins to.
#ifndef KESTREL_PLUGIN_DIR
#error "kestrel/testing/load_plugin.hpp needs KESTREL_PLUGIN_DIR (kestrel_add_gtest defines it)"
#endif

namespace kestrel::testing {

/// The loader over this build's plugin folder alone: not KESTREL_PLUGIN_PATH
/// nor the install folder, so a stale copy elsewhere cannot be the one tested.
/// Scanned once per test binary; what it found stays loaded until exit, so a
/// schema pointer from find() stays valid.
inline const PluginRegistry& build_plugins() {
  static const PluginRegistry registry({KESTREL_PLUGIN_DIR}, false);
  return registry;
}

/// A new, unconfigured instance (it keeps its library loaded) and the
/// loader's reading of its descriptor.
template <class T>
struct LoadedPlugin {
  std::shared_ptr<T> instance;
  PluginInfo info;
};

/// The plugin `name` of `slot` from this build. Throws PluginError (with the
/// loader's reason: not built, wrong ABI, unresolved symbol, ...) otherwise.
template <class T>
LoadedPlugin<T> load_plugin(const std::string& slot, const std::string& name) {
  return {build_plugins().create<T>(slot, name), build_plugins().find(slot, name)};
}

}  // namespace kestrel::testing
