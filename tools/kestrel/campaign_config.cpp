#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <stdexcept>

#include "campaign.hpp"
#include "kestrel/sim/world_generator.hpp"

namespace fs = std::filesystem;

namespace kestrel::cli {
namespace {

struct Reader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw std::runtime_error(file + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
  }
  void only(const YAML::Node& n, const std::string& where, const std::vector<std::string>& keys) const {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) fail(kv.first, "duplicate key '" + k + "' in " + where);
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        std::string all;
        for (const auto& s : keys) all += (all.empty() ? "" : ", ") + s;
        fail(kv.first, "unknown key '" + k + "' in " + where + " (keys: " + all + ")");
      }
    }
  }
  std::string path(const YAML::Node& n) const {
    if (!n.IsScalar()) fail(n, "expected a file name");
    const fs::path p = fs::path(file).parent_path() / n.Scalar();
    if (!fs::exists(p)) fail(n, "file '" + p.string() + "' does not exist");
    return fs::weakly_canonical(p).string();
  }
  Range range(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, key + ": expected [low, high]");
    Range r{n[0].as<double>(), n[1].as<double>()};
    if (!(r.lo <= r.hi)) fail(n, key + ": low must not exceed high");
    return r;
  }
};

}  // namespace

CampaignConfig load_campaign(const std::string& path) {
  CampaignConfig c;
  c.file = fs::weakly_canonical(fs::absolute(path)).string();
  Reader rd{c.file};
  YAML::Node root;
  try {
    root = YAML::LoadFile(c.file);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot read the campaign file");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(c.file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(c.file + ": expected a map");
  rd.only(root, "the campaign", {"name", "pipeline", "profiles", "seeds", "first_seed", "max_time", "randomise", "worlds"});
  try {
    c.name = root["name"] ? root["name"].as<std::string>() : fs::path(c.file).stem().string();
    if (root["seeds"]) c.seeds = root["seeds"].as<int>();
    if (root["first_seed"]) c.first_seed = root["first_seed"].as<uint64_t>();
    if (root["max_time"]) c.max_time = root["max_time"].as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(c.file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (c.seeds < 1) rd.fail(root["seeds"], "seeds must be at least 1");
  if (root["pipeline"]) c.pipeline = rd.path(root["pipeline"]);
  if (const YAML::Node ps = root["profiles"]) {
    if (!ps.IsSequence()) rd.fail(ps, "profiles: a list of config files every run includes");
    for (const YAML::Node& p : ps) c.profiles.push_back(rd.path(p));
  }
  if (const YAML::Node r = root["randomise"]) {
    rd.only(r, "randomise", {"hardware", "wind_speed"});
    if (r["wind_speed"]) c.wind_speed = rd.range(r["wind_speed"], "wind_speed");
    if (const YAML::Node h = r["hardware"])
      for (const auto& kv : h) {
        if (c.hardware.count(kv.first.Scalar())) rd.fail(kv.first, "duplicate key '" + kv.first.Scalar() + "' in randomise.hardware");
        c.hardware[kv.first.Scalar()] = rd.range(kv.second, kv.first.Scalar());
      }
  }
  const YAML::Node ws = root["worlds"];
  if (!ws || !ws.IsSequence() || ws.size() == 0) rd.fail(ws ? ws : root, "'worlds' must be a non-empty list");
  for (const YAML::Node& w : ws) {
    rd.only(w, "a world", {"name", "mission", "generate", "size", "density"});
    CampaignWorld cw;
    if (!w["name"]) rd.fail(w, "a world needs a 'name'");
    cw.name = w["name"].as<std::string>();
    if (w["mission"]) cw.mission = rd.path(w["mission"]);
    if (w["generate"]) {
      cw.generate = w["generate"].as<std::string>();
      try {
        sim::world_kind(cw.generate);
      } catch (const std::invalid_argument& e) {
        rd.fail(w["generate"], std::string("generate: ") + e.what());
      }
      if (c.pipeline.empty()) rd.fail(w, "a generated world needs the campaign's 'pipeline'");
    }
    if (cw.mission.empty() == cw.generate.empty()) rd.fail(w, "a world has either 'mission' or 'generate'");
    if (w["size"]) {
      cw.size = w["size"].as<std::vector<double>>();
      if (cw.size.size() != 3) rd.fail(w["size"], "size: [length, width, height]");
    }
    if (w["density"]) cw.density = w["density"].as<double>();
    c.worlds.push_back(cw);
  }
  return c;
}

}  // namespace kestrel::cli
