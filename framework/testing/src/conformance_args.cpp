#include "kestrel/testing/conformance_args.hpp"

#include <stdexcept>

namespace kestrel::testing {

namespace {

// Removes `opt VALUE` at i; returns VALUE.
std::string take_value(std::vector<std::string>& args, size_t i) {
  if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + " needs a value");
  std::string v = args[i + 1];
  args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
  return v;
}

}  // namespace

ConformanceTarget parse_conformance_args(std::vector<std::string>& args, bool* quick) {
  ConformanceTarget t;
  for (size_t i = 0; i < args.size();) {
    const std::string a = args[i];
    if (a == "--plugin") t.name = take_value(args, i);
    else if (a == "--slot") t.slot = take_value(args, i);
    else if (a == "--path") t.plugin_paths.push_back(take_value(args, i));
    else if (a == "--world") t.world = take_value(args, i);
    else if (a == "--real-lidar") t.real_lidar_dir = take_value(args, i);
    else if (a == "--param") {
      const std::string kv = take_value(args, i);
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param '" + kv + "': expected KEY=VALUE");
      t.params.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--quick") {
      if (quick) *quick = true;
      args.erase(args.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  return t;
}

}  // namespace kestrel::testing
