#include "offline_support.hpp"

#include "kestrel/config.hpp"

#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#ifndef KESTREL_SOURCE_DIR
#define KESTREL_SOURCE_DIR ""
#endif
#ifndef KESTREL_DATA_DIR
#define KESTREL_DATA_DIR ""
#endif

namespace kestrel::cli {

namespace {
std::string names(const ParamSchema& s) {
  std::string out;
  for (const ParamSpec& p : s.specs()) out += (out.empty() ? "" : ", ") + p.name;
  return out;
}

void check_range(const ParamSpec& s, double v, const std::string& where) {
  if ((s.min && v < *s.min) || (s.max && v > *s.max)) {
    std::ostringstream os;
    os << where << ": " << v << " is outside [" << (s.min ? std::to_string(*s.min) : "-inf") << ", "
       << (s.max ? std::to_string(*s.max) : "inf") << "]";
    throw std::invalid_argument(os.str());
  }
}

// One value, written as text (a YAML scalar or the right side of key=value).
ParamValue convert(const ParamSpec& s, std::string text, const std::string& where) {
  switch (s.type) {
    case ParamType::Bool:
      if (text == "true" || text == "1" || text == "yes") return true;
      if (text == "false" || text == "0" || text == "no") return false;
      throw std::invalid_argument(where + ": expected true or false, got '" + text + "'");
    case ParamType::Int: {
      const double v = number(text, where);
      if (v != static_cast<double>(static_cast<int64_t>(v))) throw std::invalid_argument(where + ": expected an integer");
      check_range(s, v, where);
      return static_cast<int64_t>(v);
    }
    case ParamType::Double: {
      const double v = number(text, where);
      check_range(s, v, where);
      return v;
    }
    case ParamType::String: return text;
    case ParamType::Enum:
      for (const std::string& c : s.choices)
        if (c == text) return text;
      throw std::invalid_argument(where + ": '" + text + "' is not one of the choices");
    case ParamType::Vector: {
      for (char& c : text)
        if (c == '[' || c == ']' || c == ',') c = ' ';
      std::istringstream is(text);
      std::vector<double> v;
      for (std::string w; is >> w;) {
        v.push_back(number(w, where));
        check_range(s, v.back(), where);
      }
      if (s.size && v.size() != *s.size)
        throw std::invalid_argument(where + ": expected " + std::to_string(*s.size) + " numbers, got " +
                                    std::to_string(v.size()));
      return v;
    }
  }
  throw std::invalid_argument(where + ": unsupported parameter type");
}

std::string scalar_text(const YAML::Node& n) {
  if (!n.IsSequence()) return n.as<std::string>();
  std::string out;
  for (const auto& e : n) out += e.as<std::string>() + " ";
  return out;
}
}  // namespace

double number(const std::string& text, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument(where + ": '" + text + "' is not a number");
  return v;
}

Params plugin_params(const ParamSchema& schema, const std::string& slot, const std::string& plugin,
                     const std::string& file, const std::vector<std::string>& overrides) {
  Params p = Params::defaults(schema);
  const std::string who = slot + " plugin '" + plugin + "'";
  auto set = [&](const std::string& key, const std::string& text, const std::string& from) {
    const ParamSpec* s = schema.find(key);
    if (!s) throw std::invalid_argument(from + ": " + who + " has no parameter '" + key + "' (it has: " + names(schema) + ")");
    p.set(key, convert(*s, text, from + ": " + key));
  };
  if (!file.empty()) {
    YAML::Node root;
    try {
      root = YAML::Load(merged_config_yaml(file));  // its includes merged, as a flight merges them
    } catch (const ConfigErrors& e) {
      std::string why;
      for (const ConfigIssue& i : e.issues) why += (why.empty() ? "" : "\n") + i.format();
      throw std::invalid_argument("parameter file '" + file + "':\n" + why);
    } catch (const std::exception& e) {
      throw std::invalid_argument("parameter file '" + file + "': " + e.what());
    }
    // A pipeline config works too: its section of this slot holds the parameters.
    if (root.IsMap() && root[slot] && root[slot].IsMap()) root = root[slot]["params"];
    if (root && !root.IsNull()) {
      if (!root.IsMap()) throw std::invalid_argument("parameter file '" + file + "': expected a map of parameters");
      for (const auto& kv : root) set(kv.first.as<std::string>(), scalar_text(kv.second), "parameter file '" + file + "'");
    }
  }
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("expected key=value, got '" + o + "'");
    set(o.substr(0, eq), o.substr(eq + 1), "'" + o + "'");
  }
  return p;
}

void OfflineContext::log(LogLevel level, const std::string& msg) {
  if (level == LogLevel::Debug) return;
  // A plugin may warn on every scan (degenerate geometry); the summary counts the rest.
  if (printed_ >= 10) {
    ++suppressed_;
    return;
  }
  ++printed_;
  std::cerr << "\n[" << source_ << "] " << to_string(level) << ": " << msg << "\n";
}

int run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  std::string path;
  for (const std::string& p : {std::string(KESTREL_SOURCE_DIR) + "/tools/report/" + script,
                               std::string(KESTREL_DATA_DIR) + "/" + script})
    if (fs::exists(p)) {
      path = p;
      break;
    }
  if (path.empty()) {
    std::cerr << "plot script " << script << " is not installed\n";
    return 1;
  }
  // Debian's python3 has python3-matplotlib; a python3 earlier on PATH (pyenv, venv) may not.
  std::string cmd = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  cmd += " '" + path + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
}

}  // namespace kestrel::cli
