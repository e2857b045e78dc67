// `kestrel plugins --check NAME`: the conformance suite's quick cases
// (kestrel/testing/conformance.hpp, the same code kestrel-conformance runs)
// against a plugin as this kestrel finds it, each in a process of its own,
// one line per contract point. For someone who downloaded a plugin and wants
// to know whether to trust it.
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "kestrel/testing/conformance.hpp"
#include "kestrel/testing/conformance_args.hpp"

namespace kestrel::cli {

int check_plugin(const std::string& name, Args args) {
  const bool all = take_flag(args, "--all");
  bool quick_only = !all;
  testing::ConformanceTarget target = testing::parse_conformance_args(args, nullptr);
  if (!args.empty()) throw std::invalid_argument("unexpected argument '" + args.front() + "'");
  target.name = name;
  target.default_paths = true;  // as `kestrel run` searches: plugin_paths (--path), KESTREL_PLUGIN_PATH, the install
  testing::ConformanceSubject subject(target);
  const PluginInfo& info = subject.info();
  std::cout << "conformance of " << info.slot << "/" << info.name << " " << info.version << " (" << info.library
            << ")" << (quick_only ? ", quick cases (--all for every case)" : "") << ":\n";
  int held = 0, broken = 0, skipped = 0;
  for (const auto& c : testing::conformance_cases(info.slot)) {
    if (quick_only && !c.quick) continue;
    const testing::CaseResult r = testing::run_case_isolated(c, subject);
    std::cout << "  " << std::left << std::setw(5) << to_string(r.verdict) << std::setw(46) << r.point;
    if (r.verdict == testing::Verdict::Fail) std::cout << c.contract << ": ";
    std::cout << r.message.substr(0, 400) << "\n" << std::flush;
    (r.verdict == testing::Verdict::Pass ? held : r.verdict == testing::Verdict::Fail ? broken : skipped)++;
  }
  std::cout << info.name << ": " << held << " contract points hold, " << broken << " broken, " << skipped
            << " skipped\n";
  return broken == 0 ? 0 : 1;
}

}  // namespace kestrel::cli
