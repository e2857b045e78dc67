#include "compare_ompl_log.hpp"

#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ompl_benchmark_log.hpp"

namespace fs = std::filesystem;

#ifndef KESTREL_VERSION
#define KESTREL_VERSION "0"
#endif

namespace kestrel::cli {
namespace {

std::string param_text(const ParamValue& v) {
  std::ostringstream os;
  os.precision(17);
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) os << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::vector<double>>) {
          os << "[";
          for (size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x[i];
          os << "]";
        } else os << x;
      },
      v);
  return os.str();
}

std::string host_name() {
  char buf[256] = {};
  return gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : "UNKNOWN";
}

// "2 x Intel(R) Xeon(R) ..." from /proc/cpuinfo: the times are this machine's.
std::string cpu_info() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  int cpus = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++cpus;
    if (model.empty() && line.rfind("model name", 0) == 0) model = line.substr(line.find(':') + 2);
  }
  return std::to_string(cpus) + " x " + (model.empty() ? "unknown CPU" : model) + "\n";
}

// One token: the parser keeps a line's last word.
std::string one_word(std::string s) {
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == ';') c = '_';
  return s;
}

// The run properties, in OMPL's own names where OMPL has the figure.
const std::vector<OmplProperty> kRunProperties = {
    {"time", "REAL"},                       // wall time of all the task's plans (s), as OMPL's
    {"cpu time", "REAL"},                   // CPU time of all the task's plans (s)
    {"first plan time", "REAL"},            // s
    {"max replanning time", "REAL"},        // the protocol's figure (s)
    {"max replanning cpu time", "REAL"},    // s
    {"plans", "INTEGER"},
    {"expansions", "INTEGER"},              // summed over the plans
    {"solved", "BOOLEAN"},                  // the goal reached
    {"status", "ENUM"},
    {"solution length", "REAL"},            // flown path (m); solved runs only, as OMPL
    {"trajectory duration", "REAL"},        // s; solved runs only
    {"control cost", "REAL"},               // integral of |u|^2; solved runs only
    {"solution clearance", "REAL"},         // m; solved runs only
    {"max speed", "REAL"},                  // m/s; solved runs only
    {"seed", "INTEGER"},
    {"goal", "INTEGER"},
};

std::vector<std::string> run_values(const CompareTask& t) {
  const TaskResult& r = t.r;
  const std::string none;  // not measured: OMPL leaves an unsolved run's solution properties out
  auto solved = [&](double v) { return r.success ? ompl_real(v) : none; };
  return {ompl_real(r.total_plan_time_s()),
          ompl_real(r.total_plan_cpu_s()),
          r.plan_times_s.empty() ? none : ompl_real(r.plan_times_s.front()),
          ompl_real(r.max_plan_time_s),
          ompl_real(r.max_plan_cpu_s()),
          std::to_string(r.plans),
          std::to_string(r.expansions),
          r.success ? "1" : "0",
          std::to_string(ompl_status_of(r)),
          solved(r.path_length_m),
          solved(r.duration_s),
          solved(r.control_cost),
          solved(r.min_clearance_m),
          solved(r.max_speed),
          std::to_string(t.seed),
          std::to_string(t.goal)};
}

}  // namespace

int ompl_status_of(const TaskResult& r) {
  if (r.success) return static_cast<int>(OmplStatus::ExactSolution);
  switch (r.last_status) {
    case PlanStatus::InvalidStart: return static_cast<int>(OmplStatus::InvalidStart);
    case PlanStatus::InvalidGoal: return static_cast<int>(OmplStatus::InvalidGoal);
    case PlanStatus::Timeout: return static_cast<int>(OmplStatus::Timeout);
    case PlanStatus::NoSolution: return static_cast<int>(OmplStatus::Infeasible);
    case PlanStatus::Error: return static_cast<int>(OmplStatus::Crash);
    case PlanStatus::ExactSolution:  // the plans were usable, the goal was not reached in max_replans
    case PlanStatus::ApproximateSolution: return static_cast<int>(OmplStatus::ApproximateSolution);
  }
  return static_cast<int>(OmplStatus::Unknown);
}

std::string iso8601_utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::vector<std::string> write_compare_ompl_logs(const std::string& dir, const CompareConfig& cfg,
                                                 const ProtocolSettings& ps,
                                                 const std::vector<CompareProblemInfo>& problems,
                                                 const std::vector<CompareTask>& tasks) {
  fs::create_directories(dir);
  std::string seeds;
  for (uint64_t s : cfg.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
  std::vector<std::string> files;
  for (const CompareProblemInfo& prob : problems) {
    OmplExperiment e;
    e.version = std::string("Kestrel version ") + KESTREL_VERSION;
    e.name = one_word(cfg.name + "." + prob.name);
    e.parameters = {{{"replan_ahead", "REAL"}, ompl_real(ps.replan_ahead)},
                    {{"plan_budget", "REAL"}, ompl_real(ps.budget)},
                    {{"max_replans", "INTEGER"}, std::to_string(ps.max_replans)},
                    {{"goal_tolerance", "REAL"}, ompl_real(ps.goal_tolerance)},
                    {{"fixed_charge", "BOOLEAN"}, ps.fixed_charge ? "1" : "0"}};
    e.host = host_name();
    e.start_time = prob.start_time;
    e.setup = "kestrel compare " + cfg.file + "\nproblem " + prob.name + ": " + prob.description +
              "\nThe replanning protocol (Schleich & Behnke, ICRA 2021): plan from the start, then replan from the "
              "state " + ompl_real(ps.replan_ahead) + " s ahead until the goal is reached. A run is one task (seed x "
              "goal); \"seconds per run\" is each plan's budget.\n";
    e.cpu_info = cpu_info();
    e.seed = seeds.empty() ? "0" : seeds;
    e.time_limit_s = ps.budget;
    e.memory_limit_mb = 0;  // none
    e.total_time_s = prob.seconds;
    e.enums = {ompl_status_enum()};
    for (const SlotVariant& v : cfg.variants) {
      OmplPlanner p;
      p.name = v.label;
      p.common.emplace_back("plugin", v.slot.plugin);
      for (const auto& [key, value] : v.slot.params.values()) p.common.emplace_back(key, param_text(value));
      p.properties = kRunProperties;
      for (const CompareTask& t : tasks)
        if (t.planner == v.label && t.problem == prob.name) p.runs.push_back(run_values(t));
      e.runs_per_planner = std::max(e.runs_per_planner, static_cast<int>(p.runs.size()));
      e.planners.push_back(std::move(p));
    }
    const std::string file = (fs::path(dir) / (one_word(prob.name) + ".log")).string();
    std::ostringstream text;
    write_ompl_benchmark_log(text, e);
    std::ofstream out(file);
    out << text.str();
    if (!out) throw std::runtime_error("cannot write " + file);
    files.push_back(file);
  }
  return files;
}

}  // namespace kestrel::cli
