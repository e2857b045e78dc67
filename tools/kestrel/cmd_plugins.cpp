#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "kestrel/loader.hpp"

namespace kestrel::cli {

int cmd_plugins(const Args& in) {
  Args args = in;
  const std::string check = take_option(args, "--check");
  if (!check.empty()) return check_plugin(check, args);
  const bool json = take_flag(args, "--json");
  std::vector<std::string> extra;
  for (std::string p = take_option(args, "--path"); !p.empty(); p = take_option(args, "--path")) extra.push_back(p);
  if (!args.empty()) throw std::invalid_argument("unexpected argument '" + args.front() + "'");
  PluginRegistry reg(extra);
  if (json) {
    Json arr = Json::array();
    for (const auto& p : reg.plugins())
      arr.push_back({{"name", p.name}, {"slot", p.slot}, {"version", p.version}, {"description", p.description},
                     {"library", p.library}, {"needs_ground_truth", (p.flags & kNeedsGroundTruth) != 0},
                     {"params", schema_to_json(*p.schema)}});
    std::cout << arr.dump(2) << "\n";
    for (const auto& pr : reg.problems()) std::cerr << "kestrel: could not use " << pr.library << ": " << pr.message << "\n";
    return 0;
  }
  for (const auto& slot : slot_names()) {
    std::cout << slot << ":\n";
    for (const auto& p : reg.plugins()) {
      if (p.slot != slot) continue;
      std::cout << "  " << std::left << std::setw(18) << p.name << std::setw(8) << p.version << p.description << "\n"
                << "      " << p.library << "\n";
      for (const auto& s : p.schema->specs())
        std::cout << "      - " << std::setw(22) << s.name << std::setw(8) << to_string(s.type)
                  << (s.unit.empty() ? "" : "[" + s.unit + "] ") << s.doc << "\n";
    }
  }
  for (const auto& pr : reg.problems()) std::cout << "problem: " << pr.library << ": " << pr.message << "\n";
  std::cout << "searched: ";
  for (size_t i = 0; i < reg.search_paths().size(); ++i) std::cout << (i ? ", " : "") << reg.search_paths()[i];
  std::cout << "\n";
  return 0;
}

}  // namespace kestrel::cli
