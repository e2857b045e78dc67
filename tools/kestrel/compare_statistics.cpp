#include "compare_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "compare_stats.hpp"

namespace kestrel::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// A per-task figure of merit; a failed task's is +inf.
struct Figure {
  const char* key;
  double (*of)(const TaskResult&);
};

const Figure kTaskFigures[] = {
    {"max_replan_time_ms", [](const TaskResult& r) { return r.success ? 1e3 * r.max_plan_time_s : kInf; }},
    {"max_replan_cpu_ms", [](const TaskResult& r) { return r.success ? 1e3 * r.max_plan_cpu_s() : kInf; }},
    {"trajectory_duration_s", [](const TaskResult& r) { return r.success ? r.duration_s : kInf; }},
    {"control_cost", [](const TaskResult& r) { return r.success ? r.control_cost : kInf; }},
    {"path_length_m", [](const TaskResult& r) { return r.success ? r.path_length_m : kInf; }},
};

using TaskKey = std::tuple<std::string, uint64_t, int>;  // problem, seed, goal

}  // namespace

Json median_json(const MedianEstimate& m) {
  return {{"n", m.n}, {"median", number(m.median)}, {"ci95", {number(m.ci.lo), number(m.ci.hi)}}};
}

Json paired_json(const PairedComparison& c) {
  return {{"pairs", c.pairs},
          {"reference_better", c.a_better},
          {"variant_better", c.b_better},
          {"ties", c.ties},
          {"median_difference", number(c.difference.median)},
          {"ci95", {number(c.difference.ci.lo), number(c.difference.ci.hi)}},
          {"sign_test_p", c.sign_test_p}};
}

Json compare_statistics(const std::vector<CompareTask>& tasks, const std::vector<std::string>& variants) {
  Json out = {{"method",
               "failed tasks count as +inf (null here); success: Wilson 95 % interval; medians: 95 % "
               "percentile bootstrap, 2000 resamples, std::mt19937_64 seed 1; paired: per problem, variant "
               "minus reference, two-sided exact sign test"}};
  std::map<std::string, std::map<TaskKey, const TaskResult*>> by_variant;
  for (const CompareTask& t : tasks) by_variant[t.planner][{t.problem, t.seed, t.goal}] = &t.r;

  Json per = Json::array();
  for (const std::string& v : variants) {
    const auto& rs = by_variant[v];
    int ok = 0;
    std::vector<double> plan_ms, plan_cpu_ms;
    for (const auto& [key, r] : rs) {
      ok += r->success;
      for (double t : r->plan_times_s) plan_ms.push_back(1e3 * t);
      for (double t : r->plan_cpu_times_s) plan_cpu_ms.push_back(1e3 * t);
    }
    const int n = static_cast<int>(rs.size());
    const Interval w = wilson_interval(ok, n);
    Json j = {{"variant", v},
              {"tasks", n},
              {"successes", ok},
              {"success_rate", n ? static_cast<double>(ok) / n : 0.0},
              {"success_ci95", {w.lo, w.hi}},
              {"plan_time_ms", median_json(estimate_median(plan_ms))},
              {"plan_cpu_ms", median_json(estimate_median(plan_cpu_ms))}};
    for (const Figure& f : kTaskFigures) {
      std::vector<double> x;
      for (const auto& [key, r] : rs) x.push_back(f.of(*r));
      j[f.key] = median_json(estimate_median(x));
    }
    per.push_back(j);
  }
  out["variants"] = per;

  // Each variant against the reference, on the problems both flew.
  out["paired"] = paired_against_reference(by_variant, variants, kTaskFigures,
                                           [](const Figure& f, const TaskResult* r, const TaskResult* o, double* x,
                                              double* y) {
                                             *x = f.of(*r);
                                             *y = f.of(*o);
                                             return true;
                                           });
  return out;
}

Json mission_statistics(const Json& missions, const std::vector<std::string>& variants) {
  std::vector<std::string> names;
  for (const Json& m : missions) {
    const std::string n = m["mission"];
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  Json out = Json::array();
  for (const std::string& name : names)
    for (const std::string& v : variants) {
      int n = 0, ok = 0;
      std::vector<double> times;
      for (const Json& m : missions) {
        if (m["mission"] != name || m["planner"] != v) continue;
        ++n;
        const bool success = m["success"].get<bool>();
        ok += success;
        times.push_back(success && m["mission_time_s"].is_number() ? m["mission_time_s"].get<double>() : kInf);
      }
      if (n == 0) continue;
      const Interval w = wilson_interval(ok, n);
      out.push_back({{"mission", name},
                     {"variant", v},
                     {"flights", n},
                     {"successes", ok},
                     {"success_ci95", {w.lo, w.hi}},
                     {"mission_time_s", median_json(estimate_median(times))}});
    }
  return out;
}

namespace {

std::string csv_value(const Json& j) {
  if (j.is_null()) return std::string("inf");
  std::ostringstream o;
  o << std::setprecision(10) << j.get<double>();
  return o.str();
}

// The variants and paired rows of one statistics block; `prefix` (a
// mission's "name:") before each figure.
void write_block_csv(const Json& s, const std::string& prefix, std::ostream& os) {
  const auto& val = csv_value;
  for (const Json& v : s["variants"]) {
    const std::string name = v["variant"];
    const Json& n = v.contains("flights") ? v["flights"] : v["tasks"];
    os << "variant," << name << ",," << prefix << "success_rate," << n << "," << val(v["success_rate"]) << ","
       << val(v["success_ci95"][0]) << "," << val(v["success_ci95"][1]) << ",,,,\n";
    for (const auto& [key, m] : v.items()) {
      if (!m.is_object() || !m.contains("median")) continue;
      os << "variant," << name << ",," << prefix << key << "," << m["n"] << "," << val(m["median"]) << ","
         << val(m["ci95"][0]) << "," << val(m["ci95"][1]) << ",,,,\n";
    }
  }
  for (const Json& p : s["paired"])
    for (const auto& [key, m] : p.items()) {
      if (!m.is_object()) continue;
      os << "paired," << p["variant"].get<std::string>() << "," << p["reference"].get<std::string>() << "," << prefix
         << key << "," << m["pairs"] << "," << val(m["median_difference"]) << "," << val(m["ci95"][0]) << ","
         << val(m["ci95"][1]) << "," << m["reference_better"] << "," << m["variant_better"] << "," << m["ties"] << ","
         << val(m["sign_test_p"]) << "\n";
    }
}

}  // namespace

void write_statistics_csv(const Json& s, std::ostream& os) {
  const auto& val = csv_value;
  os << "kind,variant,reference,figure,n,estimate,ci95_lo,ci95_hi,reference_better,variant_better,ties,sign_test_p\n";
  write_block_csv(s, "", os);
  for (const Json& m : s.value("missions", Json::array())) {
    const std::string what = m["mission"].get<std::string>() + ":";
    os << "mission," << m["variant"].get<std::string>() << ",," << what << "success_rate," << m["flights"] << ","
       << val(Json(m["successes"].get<double>() / m["flights"].get<double>())) << "," << val(m["success_ci95"][0])
       << "," << val(m["success_ci95"][1]) << ",,,,\n";
    const Json& t = m["mission_time_s"];
    os << "mission," << m["variant"].get<std::string>() << ",," << what << "mission_time_s," << t["n"] << ","
       << val(t["median"]) << "," << val(t["ci95"][0]) << "," << val(t["ci95"][1]) << ",,,,\n";
  }
  // A slot compare's blocks per mission.
  for (const Json& m : s.value("per_mission", Json::array()))
    write_block_csv(m, m["mission"].get<std::string>() + ":", os);
}

namespace {
// "12.3 [10.1, 15.0]", infinities as "inf".
std::string with_ci(const Json& estimate, const Json& ci, int precision) {
  auto f = [&](const Json& j) {
    if (j.is_null()) return std::string("inf");
    std::ostringstream o;
    o << std::fixed << std::setprecision(precision) << j.get<double>();
    return o.str();
  };
  return f(estimate) + " [" + f(ci[0]) + ", " + f(ci[1]) + "]";
}
}  // namespace

void print_statistics(const Json& s, std::ostream& os) {
  const bool tasks = std::any_of(s["variants"].begin(), s["variants"].end(),
                                 [](const Json& v) { return v["tasks"].get<int>() > 0; });
  if (tasks)
    os << "\nmedians with 95 % intervals (a failed task counts as inf)\n"
       << std::left << std::setw(26) << "planner" << std::setw(24) << "success [Wilson]" << std::setw(26)
       << "max replan ms" << std::setw(24) << "max replan CPU ms" << std::setw(24) << "plan CPU ms" << std::setw(24)
       << "duration s" << "cost\n";
  for (const Json& v : s["variants"]) {
    if (v["tasks"].get<int>() == 0) continue;  // a compare of missions only
    std::ostringstream succ;
    succ << v["successes"].get<int>() << "/" << v["tasks"].get<int>() << " [" << std::fixed << std::setprecision(0)
         << 100 * v["success_ci95"][0].get<double>() << "-" << 100 * v["success_ci95"][1].get<double>() << "%]";
    auto m = [&](const char* k, int p) { return with_ci(v[k]["median"], v[k]["ci95"], p); };
    os << std::left << std::setw(26) << v["variant"].get<std::string>() << std::setw(24) << succ.str()
       << std::setw(26) << m("max_replan_time_ms", 1) << std::setw(24) << m("max_replan_cpu_ms", 1) << std::setw(24)
       << m("plan_cpu_ms", 2) << std::setw(24) << m("trajectory_duration_s", 1) << m("control_cost", 1) << "\n";
  }
  for (const Json& m : s.value("missions", Json::array())) {
    const Json& t = m["mission_time_s"];
    os << "  mission " << m["mission"].get<std::string>() << " / " << m["variant"].get<std::string>() << ": "
       << m["successes"].get<int>() << "/" << m["flights"].get<int>() << " flights succeeded [" << std::fixed
       << std::setprecision(0) << 100 * m["success_ci95"][0].get<double>() << "-"
       << 100 * m["success_ci95"][1].get<double>() << "%], median mission time " << with_ci(t["median"], t["ci95"], 1)
       << " s\n";
  }
  if (s["paired"].empty() || !tasks) return;
  os << "\npaired per problem: variant - reference, median [95 % CI]; better reference/variant/tie; sign test p\n";
  for (const Json& p : s["paired"]) {
    os << "  " << p["variant"].get<std::string>() << " - " << p["reference"].get<std::string>() << ":\n";
    for (const char* k : {"max_replan_time_ms", "trajectory_duration_s", "control_cost"}) {
      const Json& m = p[k];
      os << "    " << std::left << std::setw(24) << k << std::setw(30) << with_ci(m["median_difference"], m["ci95"], 2)
         << m["reference_better"].get<int>() << "/" << m["variant_better"].get<int>() << "/" << m["ties"].get<int>()
         << "  p = " << std::setprecision(3) << std::defaultfloat << m["sign_test_p"].get<double>() << "\n";
    }
  }
}

}  // namespace kestrel::cli
