#include "compare_flights.hpp"

#include <filesystem>
#include <iostream>

#include "commands.hpp"

namespace fs = std::filesystem;

namespace kestrel::cli {

void check_missions(const CompareConfig& cfg, const PluginRegistry& reg) {
  for (const auto& mfile : cfg.missions) load_pipeline(mfile, reg);
}

std::vector<Flight> fly_variants(const CompareConfig& cfg, const PluginRegistry& reg, const std::string& out) {
  std::vector<Flight> flights;
  const std::vector<uint64_t> seeds = cfg.seeds.empty() ? std::vector<uint64_t>{1} : cfg.seeds;
  for (const auto& mfile : cfg.missions) {
    const std::string stem = fs::path(mfile).stem().string();
    for (const auto& v : cfg.variants) {
      for (const uint64_t seed : seeds) {
        PipelineConfig pc = load_pipeline(mfile, reg);
        pc.slots[cfg.slot] = v.slot;
        RunOptions o;
        o.progress = false;
        o.seed = seed;
        o.out_dir = out + "/missions/" + v.label + "/" + stem + "/" + std::to_string(seed);
        Flight f{v.label, pc.mission.name, seed, run_pipeline(pc, reg, o)};
        std::cerr << "mission " << stem << " with " << v.label << " seed " << seed << ": "
                  << (f.result.success ? "success" : "FAILED " + f.result.failure) << "\n";
        const bool stopped = f.result.summary.contains("stopped_by_signal");
        flights.push_back(std::move(f));
        // A signal lands the flight and ends it; the compare ends with it
        // (the flights so far are reported) instead of flying the next one.
        if (stopped) {
          std::cerr << "kestrel compare: stopped by " << flights.back().result.summary["stopped_by_signal"].get<std::string>()
                    << " after " << flights.size() << " flights\n";
          return flights;
        }
      }
    }
  }
  return flights;
}

void make_compare_plots(const std::string& out) {
  const std::string script = report_script();
  if (script.empty()) return;
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = py + " '" + (fs::path(script).parent_path() / "compare_plots.py").string() + "' '" + out + "'";
  if (std::system(cmd.c_str()) != 0) std::cerr << "kestrel compare: warning: plots could not be made\n";
}

}  // namespace kestrel::cli
