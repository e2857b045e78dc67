// A campaign's results: per world and per world kind, the success rate,
// collisions, failsafe triggers and time distributions; campaign.json (rows
// and aggregates, what --merge reads back), campaign.csv and the terminal table.
#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "campaign.hpp"

namespace kestrel::cli {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

Json aggregate_of(const std::vector<const Json*>& rows) {
  int ok = 0, collided = 0, collisions = 0, failsafe_runs = 0, crashed = 0;
  std::vector<double> times, walls, tracking;
  std::map<std::string, int> failures;
  for (const Json* r : rows) {
    ok += (*r)["success"].get<bool>();
    const int c = (*r)["collisions"].get<int>();
    collisions += c;
    collided += c > 0;
    failsafe_runs += (*r)["failsafes"].get<int>() > 0;
    crashed += r->value("crashed", false);
    if ((*r)["success"].get<bool>()) times.push_back(r->value("mission_time_s", 0.0));
    if (r->contains("wall_time_s")) walls.push_back((*r)["wall_time_s"].get<double>());
    if (r->contains("max_tracking_error_m")) tracking.push_back((*r)["max_tracking_error_m"].get<double>());
    if (!(*r)["success"].get<bool>()) ++failures[(*r)["failure"].get<std::string>().substr(0, 60)];
  }
  const double n = static_cast<double>(rows.size());
  Json f = Json::object();
  for (const auto& [why, k] : failures) f[why] = k;
  return {{"runs", rows.size()}, {"success_rate", n > 0 ? ok / n : 0.0}, {"successes", ok},
          {"collisions", collisions}, {"runs_with_collision", collided}, {"runs_with_failsafe", failsafe_runs},
          {"crashed", crashed}, {"mission_time_s", {{"median", quantile(times, 0.5)}, {"p95", quantile(times, 0.95)},
                                                    {"max", quantile(times, 1.0)}}},
          {"max_tracking_error_m", {{"median", quantile(tracking, 0.5)}, {"max", quantile(tracking, 1.0)}}},
          {"wall_time_s", {{"median", quantile(walls, 0.5)}}}, {"failures", f}};
}

std::string csv_field(const Json& v) {
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    std::replace(s.begin(), s.end(), '"', '\'');
    return "\"" + s + "\"";
  }
  return v.is_null() ? "" : v.dump();
}

}  // namespace

Json aggregate_campaign(const std::vector<Json>& rows) {
  std::map<std::string, std::vector<const Json*>> by_world, by_kind;
  std::vector<const Json*> all;
  for (const Json& r : rows) {
    by_world[r["world"].get<std::string>()].push_back(&r);
    by_kind[r["kind"].get<std::string>()].push_back(&r);
    all.push_back(&r);
  }
  Json out = {{"all", aggregate_of(all)}, {"worlds", Json::object()}, {"kinds", Json::object()}};
  for (const auto& [w, rs] : by_world) out["worlds"][w] = aggregate_of(rs);
  for (const auto& [k, rs] : by_kind) out["kinds"][k] = aggregate_of(rs);
  return out;
}

void write_campaign(const std::string& out_dir, const std::string& name, const std::vector<Json>& rows) {
  const Json agg = aggregate_campaign(rows);
  std::ofstream(out_dir + "/campaign.json") << Json{{"name", name}, {"rows", rows}, {"aggregate", agg}}.dump(1) << "\n";
  std::ofstream csv(out_dir + "/campaign.csv");
  const std::vector<std::string> cols = {"world", "kind", "seed", "success", "failure", "collisions", "failsafes",
                                         "mission_time_s", "max_tracking_error_m", "min_clearance_m", "wall_time_s"};
  for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  csv << "\n";
  for (const Json& r : rows) {
    for (size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << (r.contains(cols[i]) ? csv_field(r[cols[i]]) : "");
    csv << "\n";
  }
  std::cout << "\ncampaign " << name << ": " << rows.size() << " runs\n";
  std::cout << std::left << std::setw(18) << "world" << std::right << std::setw(6) << "runs" << std::setw(10)
            << "success" << std::setw(11) << "collided" << std::setw(11) << "failsafe" << std::setw(9) << "crashed"
            << std::setw(12) << "time med" << std::setw(10) << "p95" << "\n";
  auto line = [](const std::string& w, const Json& a) {
    std::cout << std::left << std::setw(18) << w << std::right << std::setw(6) << a["runs"].get<int>() << std::setw(9)
              << std::fixed << std::setprecision(1) << 100 * a["success_rate"].get<double>() << "%" << std::setw(11)
              << a["runs_with_collision"].get<int>() << std::setw(11) << a["runs_with_failsafe"].get<int>()
              << std::setw(9) << a["crashed"].get<int>() << std::setw(11) << a["mission_time_s"]["median"].get<double>()
              << "s" << std::setw(9) << a["mission_time_s"]["p95"].get<double>() << "s\n";
  };
  for (auto it = agg["worlds"].begin(); it != agg["worlds"].end(); ++it) line(it.key(), it.value());
  for (auto it = agg["kinds"].begin(); it != agg["kinds"].end(); ++it) line("[" + it.key() + "]", it.value());
  line("all", agg["all"]);
  std::cout << "results: " << out_dir << "/campaign.csv, campaign.json\n";
}

}  // namespace kestrel::cli
