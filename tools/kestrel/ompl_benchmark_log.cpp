#include "ompl_benchmark_log.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kestrel::cli {
namespace {

// Every field is one line of the log; the run values are "; "-separated.
void check_line(const std::string& what, const std::string& s) {
  if (s.find('\n') != std::string::npos || s.find('\r') != std::string::npos)
    throw std::invalid_argument("OMPL benchmark log: " + what + " '" + s + "' holds a line break");
}

void check_value(const std::string& what, const std::string& s) {
  check_line(what, s);
  if (s.find(';') != std::string::npos)
    throw std::invalid_argument("OMPL benchmark log: " + what + " '" + s + "' holds a ';' (the run separator)");
}

void check_property(const std::string& what, const OmplProperty& p) {
  check_value(what + " name", p.name);
  if (p.name.empty() || p.type.empty() || p.type.find(' ') != std::string::npos)
    throw std::invalid_argument("OMPL benchmark log: " + what + " '" + p.name + "' needs a name and a one-word type");
}

// The multi-line fields sit between "<<<|" and "|>>>" lines: a line of the
// text that starts with "|>>>" would end the field early.
void block(std::ostream& out, const std::string& text) {
  out << "<<<|\n" << text;
  if (!text.empty() && text.back() != '\n') out << "\n";
  out << "|>>>\n";
}

}  // namespace

std::string ompl_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

OmplEnum ompl_status_enum() {
  return {"status",
          {"Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
           "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible"}};
}

void write_ompl_benchmark_log(std::ostream& out, const OmplExperiment& e) {
  if (e.name.empty() || e.name.find_first_of(" \t\n") != std::string::npos)
    throw std::invalid_argument("OMPL benchmark log: experiment name '" + e.name + "' must be one word");
  if (e.planners.empty()) throw std::invalid_argument("OMPL benchmark log: experiment '" + e.name + "' has no planners");
  check_line("version", e.version);
  check_line("host", e.host);
  check_line("start time", e.start_time);
  check_value("seed", e.seed);
  if (e.seed.empty() || e.seed.find(' ') != std::string::npos)
    throw std::invalid_argument("OMPL benchmark log: the seed '" + e.seed + "' must be one token");
  for (const auto& l : {e.setup, e.cpu_info})
    if (l.find("\n|>>>") != std::string::npos || l.rfind("|>>>", 0) == 0)
      throw std::invalid_argument("OMPL benchmark log: a setup or CPU text line starts with |>>>");

  out << e.version << "\n";
  out << "Experiment " << e.name << "\n";
  out << e.parameters.size() << " experiment properties\n";
  for (const auto& [p, v] : e.parameters) {
    check_property("experiment property", p);
    check_line("experiment property " + p.name, v);
    out << p.name << " " << p.type << " = " << v << "\n";
  }
  out << "Running on " << (e.host.empty() ? "UNKNOWN" : e.host) << "\n";
  out << "Starting at " << e.start_time << "\n";
  block(out, e.setup);
  block(out, e.cpu_info);
  out << e.seed << " is the random seed\n";
  out << ompl_real(e.time_limit_s) << " seconds per run\n";
  out << ompl_real(e.memory_limit_mb) << " MB per run\n";
  out << e.runs_per_planner << " runs per planner\n";
  out << ompl_real(e.total_time_s) << " seconds spent to collect the data\n";
  out << e.enums.size() << (e.enums.size() == 1 ? " enum type\n" : " enum types\n");
  for (const OmplEnum& en : e.enums) {
    check_value("enum name", en.name);
    out << en.name;
    for (const std::string& v : en.values) {
      check_line("enum " + en.name + " value", v);
      if (v.find('|') != std::string::npos) throw std::invalid_argument("OMPL benchmark log: enum value '" + v + "' holds a '|'");
      out << '|' << v;
    }
    out << "\n";
  }
  out << e.planners.size() << " planners\n";
  for (const OmplPlanner& p : e.planners) {
    check_value("planner name", p.name);
    if (p.name.empty()) throw std::invalid_argument("OMPL benchmark log: a planner without a name");
    out << p.name << "\n";
    out << p.common.size() << " common properties\n";
    for (const auto& [k, v] : p.common) {
      check_line("planner " + p.name + " property", k + v);
      out << k << " = " << v << "\n";
    }
    out << p.properties.size() << " properties for each run\n";
    for (const OmplProperty& prop : p.properties) {
      check_property("planner " + p.name + " run property", prop);
      out << prop.name << " " << prop.type << "\n";
    }
    out << p.runs.size() << " runs\n";
    for (size_t r = 0; r < p.runs.size(); ++r) {
      const auto& values = p.runs[r];
      if (values.size() != p.properties.size())
        throw std::invalid_argument("OMPL benchmark log: planner " + p.name + " run " + std::to_string(r) + " has " +
                                    std::to_string(values.size()) + " values for " +
                                    std::to_string(p.properties.size()) + " properties");
      for (const std::string& v : values) {
        check_value("planner " + p.name + " run value", v);
        out << v << "; ";
      }
      out << "\n";
    }
    out << ".\n";
  }
}

}  // namespace kestrel::cli
