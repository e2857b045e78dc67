#include "compare_slot.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "compare_statistics.hpp"
#include "compare_stats.hpp"

namespace kestrel::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// The figures every slot reports: whether the flight stayed clear, and how long it took.
const std::vector<SlotFigure>& common_figures() {
  static const std::vector<SlotFigure> f = {
      {"collisions", "/collisions", "", "contacts with the world", false},
      {"mission_time_s", "/mission_time_s", "s", "simulated time to the end of the mission"},
  };
  return f;
}

// Per slot: its own figures in summary.json (flight_metrics.cpp, map_truth.cpp,
// the plugins' report() under modules/<slot>).
const std::map<std::string, std::vector<SlotFigure>>& own_figures() {
  static const std::map<std::string, std::vector<SlotFigure>> f = {
      {"odometry",
       {{"odometry_ate_rmse_m", "/odometry_ate_rmse_m", "m",
         "ATE: RMSE of the odometry's positions against the truth (its map frame is anchored at the true start)"},
        {"scan_time_median_ms", "/modules/odometry/median_scan_ms", "ms", "median compute time per scan (wall)"},
        {"odometry_rejected", "/odometry_rejected", "", "odometry estimates the flight loop refused"}}},
      {"mapping",
       {{"phantom_share_median", "/map_phantoms/share_median", "",
         "map agreement: share of occupied voxels more than two voxels from every true surface (median of the checks)"},
        {"near_phantom_share_median", "/map_phantoms/near_share_median", "",
         "the same within 5 m of the vehicle, where a plan meets it"},
        {"near_phantoms_max", "/map_phantoms/near_phantoms_max", "voxels", "most phantoms within 5 m at a check"},
        {"insert_median_ms", "/modules/mapping/insert_median_ms", "ms", "median time to insert a scan (wall)"},
        {"insert_max_ms", "/modules/mapping/insert_max_ms", "ms", "longest insert (wall)"},
        {"map_memory_bytes", "/modules/mapping/memory_bytes", "B", "the map's memory at the end"}}},
      {"estimation",
       {{"estimate_position_rmse_m", "/estimate_position_rmse_m", "m", "RMSE of the state estimate's position"},
        {"velocity_rmse_mps", "/velocity_rmse_mps", "m/s", "RMSE of the state estimate's velocity"}}},
      {"tracking",
       {{"max_tracking_error_m", "/max_tracking_error_m", "m", "largest distance of the vehicle from the planned path"},
        {"velocity_rmse_mps", "/velocity_rmse_mps", "m/s", "RMSE of the state estimate's velocity"}}},
      {"control",
       {{"max_tracking_error_m", "/max_tracking_error_m", "m", "largest distance of the vehicle from the planned path"},
        {"velocity_rmse_mps", "/velocity_rmse_mps", "m/s", "RMSE of the state estimate's velocity"}}},
  };
  return f;
}

// A figure of a row as the statistics take it: +inf for a failed flight
// (where the figure says so), NaN where the flight did not measure it.
double sample_value(const Json& row, const SlotFigure& f) {
  if (f.inf_on_failure && !row["success"].get<bool>()) return kInf;
  const Json& v = row[f.key];
  return v.is_number() ? v.get<double>() : kMissing;
}

Json block(const Json& rows, const std::vector<std::string>& variants, const std::vector<SlotFigure>& figures) {
  using Key = std::pair<std::string, uint64_t>;  // mission, seed
  std::map<std::string, std::map<Key, const Json*>> by_variant;
  for (const Json& r : rows) by_variant[r["variant"]][{r["mission"], r["seed"].get<uint64_t>()}] = &r;
  Json per = Json::array();
  for (const std::string& v : variants) {
    const auto& rs = by_variant[v];
    int ok = 0;
    for (const auto& [key, r] : rs) ok += (*r)["success"].get<bool>();
    const int n = static_cast<int>(rs.size());
    const Interval w = wilson_interval(ok, n);
    Json j = {{"variant", v}, {"flights", n}, {"successes", ok},
              {"success_rate", n ? static_cast<double>(ok) / n : 0.0}, {"success_ci95", {w.lo, w.hi}}};
    for (const SlotFigure& f : figures) {
      std::vector<double> x;
      for (const auto& [key, r] : rs)
        if (const double s = sample_value(*r, f); !std::isnan(s)) x.push_back(s);
      j[f.key] = median_json(estimate_median(x));
    }
    per.push_back(j);
  }
  const Json paired = paired_against_reference(
      by_variant, variants, figures, [](const SlotFigure& f, const Json* r, const Json* o, double* x, double* y) {
        *x = sample_value(*r, f);
        *y = sample_value(*o, f);
        return !std::isnan(*x) && !std::isnan(*y);  // a figure either flight did not measure: no pair
      });
  return {{"variants", per}, {"paired", paired}};
}

std::string with_ci(const Json& estimate, const Json& ci) {
  auto f = [](const Json& j) {
    if (j.is_null()) return std::string("inf");
    std::ostringstream o;
    o << std::setprecision(3) << j.get<double>();
    return o.str();
  };
  return f(estimate) + " [" + f(ci[0]) + ", " + f(ci[1]) + "]";
}

}  // namespace

std::vector<SlotFigure> slot_figures(const std::string& slot) {
  const auto it = own_figures().find(slot);
  if (it == own_figures().end())
    throw std::invalid_argument("no flight figures for the '" + slot + "' slot");
  std::vector<SlotFigure> f = it->second;
  f.insert(f.end(), common_figures().begin(), common_figures().end());
  return f;
}

Json flight_row(const Flight& fl, const std::vector<SlotFigure>& figures) {
  const Json& s = fl.result.summary;
  Json row = {{"variant", fl.variant}, {"mission", fl.mission}, {"seed", fl.seed},
              {"success", fl.result.success}, {"failure", fl.result.failure}};
  for (const SlotFigure& f : figures) {
    const Json::json_pointer p(f.pointer);
    row[f.key] = s.contains(p) && s.at(p).is_number() ? s.at(p) : Json(nullptr);
  }
  return row;
}

Json slot_statistics(const Json& rows, const std::vector<std::string>& variants,
                     const std::vector<SlotFigure>& figures) {
  Json out = block(rows, variants, figures);
  out["method"] =
      "per flight; a failed flight counts as +inf (null here) in every figure but collisions; success: Wilson 95 % "
      "interval; medians: 95 % percentile bootstrap, 2000 resamples, std::mt19937_64 seed 1; paired: per mission "
      "and seed, variant minus reference, two-sided exact sign test";
  std::vector<std::string> missions;
  for (const Json& r : rows)
    if (std::find(missions.begin(), missions.end(), r["mission"]) == missions.end()) missions.push_back(r["mission"]);
  Json per = Json::array();
  for (const std::string& m : missions) {
    Json sub = Json::array();
    for (const Json& r : rows)
      if (r["mission"] == m) sub.push_back(r);
    Json b = block(sub, variants, figures);
    b["mission"] = m;
    per.push_back(b);
  }
  out["per_mission"] = per;
  return out;
}

void write_flights_csv(const Json& rows, const std::vector<SlotFigure>& figures, std::ostream& os) {
  os << "variant,mission,seed,success,failure";
  for (const SlotFigure& f : figures) os << "," << f.key;
  os << "\n";
  for (const Json& r : rows) {
    std::string failure = r["failure"];
    std::replace(failure.begin(), failure.end(), '"', '\'');
    os << r["variant"].get<std::string>() << "," << r["mission"].get<std::string>() << "," << r["seed"] << ","
       << r["success"].get<bool>() << ",\"" << failure << "\"";
    for (const SlotFigure& f : figures) {
      os << ",";
      if (!r[f.key].is_null()) os << std::setprecision(10) << r[f.key].get<double>();
    }
    os << "\n";
  }
}

void print_slot_statistics(const Json& s, const std::vector<SlotFigure>& figures, std::ostream& os) {
  os << "\nper flight, medians with 95 % intervals (a failed flight counts as inf)\n";
  for (const Json& v : s["variants"]) {
    os << "  " << v["variant"].get<std::string>() << ": " << v["successes"].get<int>() << "/"
       << v["flights"].get<int>() << " flights succeeded [" << std::fixed << std::setprecision(0)
       << 100 * v["success_ci95"][0].get<double>() << "-" << 100 * v["success_ci95"][1].get<double>() << "%]\n"
       << std::defaultfloat;
    for (const SlotFigure& f : figures)
      os << "    " << std::left << std::setw(28) << f.key << std::right << with_ci(v[f.key]["median"], v[f.key]["ci95"])
         << (f.unit.empty() ? "" : " " + f.unit) << "\n";
  }
  if (s["paired"].empty()) return;
  os << "\npaired per mission and seed: variant - reference, median [95 % CI]; better reference/variant/tie; sign "
        "test p\n";
  for (const Json& p : s["paired"]) {
    os << "  " << p["variant"].get<std::string>() << " - " << p["reference"].get<std::string>() << ":\n";
    for (const SlotFigure& f : figures) {
      const Json& m = p[f.key];
      os << "    " << std::left << std::setw(28) << f.key << std::setw(40)
         << with_ci(m["median_difference"], m["ci95"]) + " " << m["reference_better"].get<int>() << "/"
         << m["variant_better"].get<int>() << "/" << m["ties"].get<int>() << "  p = " << std::setprecision(3)
         << m["sign_test_p"].get<double>() << "\n";
    }
  }
}

}  // namespace kestrel::cli
