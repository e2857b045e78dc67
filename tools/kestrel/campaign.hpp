#pragma once
// `kestrel campaign`: one pipeline flown over many seeds and worlds (the
// paper's worlds with their missions, and generated ones), with randomised
// sensor noise and wind; runs in parallel processes, sharded for a batch
// scheduler, results merged. docs/campaigns.md.
#include <map>
#include <string>
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/types.hpp"

namespace kestrel::cli {

/// A uniform range [lo, hi] drawn once per run.
struct Range {
  double lo = 0, hi = 0;
};

struct CampaignWorld {
  std::string name;
  std::string mission;    ///< a mission config (paper world), absolute; "" for generated
  std::string generate;   ///< cluttered_hall | pillar_forest | rooms; "" for a mission config
  std::vector<double> size = {30, 20, 8};  ///< generated: length, width, height (m)
  double density = 0.5;   ///< generated: clutter 0..1
};

struct CampaignConfig {
  std::string file, name;
  std::string pipeline;  ///< the pipeline generated worlds fly (absolute)
  /// Configs every run includes after its mission or pipeline (absolute):
  /// a sim profile such as configs/profiles/realistic.yaml.
  std::vector<std::string> profiles;
  int seeds = 10;
  uint64_t first_seed = 1;
  double max_time = 300;
  std::map<std::string, Range> hardware;  ///< randomised hardware params
  Range wind_speed;                       ///< mean wind, in a random horizontal direction
  std::vector<CampaignWorld> worlds;
};

/// Parses a campaign file; throws std::runtime_error("FILE:LINE: ...").
CampaignConfig load_campaign(const std::string& path);

/// One flight of the campaign.
struct CampaignRun {
  std::string world, kind;  ///< kind: "paper" or the generator's name
  uint64_t seed = 0;
  std::string dir;          ///< its output folder (config.yaml, summary.json, log.txt)
  bool kept = false;        ///< flown before with this very config (--resume): its summary stands
};

/// Writes the run folders (config.yaml, generated world.yaml) for runs
/// index % shard_count == shard (index over worlds, then seeds), and returns
/// those runs seed by seed, every world at each seed: a campaign cut short has
/// as many seeds of every world. With `resume`, a run whose folder holds a
/// summary.json and the same config.yaml is kept, not flown again (a requeued
/// batch job picks up where it was stopped).
std::vector<CampaignRun> materialise_runs(const CampaignConfig& c, const std::string& out_dir, int shard,
                                          int shard_count, bool resume = false);

/// Flies the runs with `jobs` parallel `kestrel run` processes; returns one
/// row per run (summary figures, or the crash).
std::vector<Json> fly_runs(const std::vector<CampaignRun>& runs, int jobs);

/// Per-world and per-kind aggregates of rows: success rate, collisions,
/// failsafe triggers, mission-time distribution.
Json aggregate_campaign(const std::vector<Json>& rows);
/// campaign.json, campaign.csv and the terminal table.
void write_campaign(const std::string& out_dir, const std::string& name, const std::vector<Json>& rows);

}  // namespace kestrel::cli
