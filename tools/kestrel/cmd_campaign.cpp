// `kestrel campaign CONFIG [--seeds N] [--jobs J] [--shard i/n] [--resume] --out DIR`
// `kestrel campaign --merge DIR... --out DIR`
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include "campaign.hpp"
#include "commands.hpp"
#include "kestrel/config.hpp"

namespace fs = std::filesystem;

namespace kestrel::cli {
namespace {

constexpr const char* kUsage =
    "usage: kestrel campaign CONFIG [--seeds N] [--jobs J] [--shard i/n] [--resume] --out DIR\n"
    "       kestrel campaign --merge DIR [DIR...] --out DIR\n";

std::pair<int, int> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  try {
    if (slash != std::string::npos) {
      const int i = std::stoi(s.substr(0, slash)), n = std::stoi(s.substr(slash + 1));
      if (n >= 1 && i >= 0 && i < n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw std::runtime_error("--shard '" + s + "': expected i/n with 0 <= i < n (e.g. 3/16)");
}

int merge(Args dirs, const std::string& out) {
  std::vector<Json> rows;
  std::set<std::pair<std::string, uint64_t>> seen;
  std::string name;
  for (const std::string& d : dirs) {
    std::ifstream in(d + "/campaign.json");
    if (!in) throw std::runtime_error(d + ": no campaign.json (not a campaign shard's output?)");
    const Json j = Json::parse(in);
    if (name.empty()) name = j["name"];
    for (const Json& r : j["rows"])
      if (seen.insert({r["world"].get<std::string>(), r["seed"].get<uint64_t>()}).second) rows.push_back(r);
      else std::cerr << "kestrel campaign: " << d << ": " << r["world"] << " seed " << r["seed"] << " twice; kept the first\n";
  }
  fs::create_directories(out);
  write_campaign(out, name, rows);
  return 0;
}

}  // namespace

int cmd_campaign(const Args& in) {
  Args args = in;
  const std::string out = take_option(args, "--out");
  const bool merging = take_flag(args, "--merge");
  const bool resume = take_flag(args, "--resume");
  try {
    if (out.empty()) throw std::runtime_error("--out DIR is required");
    if (merging) {
      if (args.empty()) throw std::runtime_error("--merge needs the shards' output folders");
      return merge(args, out);
    }
    const std::string seeds = take_option(args, "--seeds"), jobs_s = take_option(args, "--jobs"),
                      shard_s = take_option(args, "--shard", "0/1");
    if (args.size() != 1) throw std::runtime_error("expected one campaign file");
    CampaignConfig c = load_campaign(args[0]);
    if (!seeds.empty()) c.seeds = std::stoi(seeds);
    const auto [shard, shards] = parse_shard(shard_s);
    const int jobs = jobs_s.empty() ? std::max(1u, std::thread::hardware_concurrency()) : std::stoi(jobs_s);
    fs::create_directories(out);
    const std::vector<CampaignRun> runs = materialise_runs(c, out, shard, shards, resume);
    // Every run's config is validated before anything flies: a typo costs seconds, not a night.
    PluginRegistry reg;
    for (const CampaignRun& r : runs) load_pipeline(r.dir + "/config.yaml", reg);
    std::cerr << "kestrel campaign: " << runs.size() << " runs (shard " << shard << "/" << shards << "), " << jobs
              << " at a time\n";
    write_campaign(out, c.name, fly_runs(runs, jobs));
    return 0;
  } catch (const ConfigErrors& e) {
    for (const auto& i : e.issues) std::cerr << i.format() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kestrel campaign: " << e.what() << "\n" << kUsage;
    return 2;
  }
}

}  // namespace kestrel::cli
