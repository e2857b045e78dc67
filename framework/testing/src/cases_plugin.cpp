// The cases every plugin runs, whatever its slot (kestrel/plugin.hpp,
// kestrel/params.hpp): its descriptor and schema, its parameters at their
// limits and beyond them, the lifecycle, the report.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <regex>
#include <set>
#include <sstream>

#include "cases.hpp"

namespace kestrel::testing {

namespace {

// A value as a config file would write it, for ConformanceSubject::admit().
std::string yaml_text(const ParamValue& v) {
  std::ostringstream os;
  os << std::setprecision(17);
  if (const bool* b = std::get_if<bool>(&v)) os << (*b ? "true" : "false");
  else if (const int64_t* i = std::get_if<int64_t>(&v)) os << *i;
  else if (const double* d = std::get_if<double>(&v)) os << *d;
  else if (const std::string* s = std::get_if<std::string>(&v)) os << Json(*s).dump();  // a JSON string is YAML
  else {
    os << "[";
    const auto& vec = std::get<std::vector<double>>(v);
    for (size_t k = 0; k < vec.size(); ++k) os << (k ? ", " : "") << vec[k];
    os << "]";
  }
  return os.str();
}

bool type_matches(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::Bool: return std::holds_alternative<bool>(s.default_value);
    case ParamType::Int: return std::holds_alternative<int64_t>(s.default_value);
    case ParamType::Double: return std::holds_alternative<double>(s.default_value);
    case ParamType::String:
    case ParamType::Enum: return std::holds_alternative<std::string>(s.default_value);
    case ParamType::Vector: return std::holds_alternative<std::vector<double>>(s.default_value);
  }
  return false;
}

std::string descriptor_valid(ConformanceSubject& s) {
  const PluginInfo& i = s.info();
  require(i.descriptor && i.descriptor->abi_version == kAbiVersion, "ABI version differs from the framework's");
  require(is_slot(i.slot), "slot '" + i.slot + "' is not one of the seven");
  require(std::regex_match(i.name, std::regex("[a-z][a-z0-9_]*")), "name '" + i.name + "' is not a lower-case word");
  require(std::regex_match(i.version, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+([-+].*)?")),
          "version '" + i.version + "' is not semantic (MAJOR.MINOR.PATCH)");
  require(!i.description.empty(), "the description is empty");
  require(i.schema != nullptr, "no parameter schema");
  std::set<std::string> seen;
  for (const auto& p : s.schema().specs()) {
    const std::string k = "parameter '" + p.name + "': ";
    require(std::regex_match(p.name, std::regex("[a-z][a-z0-9_]*")), k + "the key is not a lower-case word");
    require(seen.insert(p.name).second, k + "declared twice");
    require(!p.doc.empty(), k + "no doc line");
    if (p.required) continue;  // no default to check
    require(type_matches(p), k + "the default is not a " + to_string(p.type));
    require(!(p.min && p.max && *p.min > *p.max), k + "min > max");
    if (p.type == ParamType::Enum) {
      require(!p.choices.empty(), k + "an enum without choices");
      require(std::find(p.choices.begin(), p.choices.end(), std::get<std::string>(p.default_value)) != p.choices.end(),
              k + "the default is not one of the choices");
    }
    if (p.type == ParamType::Vector && p.size)
      require(std::get<std::vector<double>>(p.default_value).size() == *p.size, k + "the default has the wrong length");
  }
  return std::to_string(s.schema().specs().size()) + " parameters";
}

// Defaults pass the config reader's admission, key by key, and configure.
std::string defaults_validate(ConformanceSubject& s) {
  const Params base = s.params();
  for (const auto& p : s.schema().specs()) {
    if (p.required) continue;
    const auto m = s.admit(base, p.name, yaml_text(p.default_value), nullptr);
    require(m.empty(), "the default of '" + p.name + "' is refused by its own schema: " + (m.empty() ? "" : m.front()));
  }
  s.make<Plugin>(base);
  return "";
}

// Each number at both ends of its range (each Vector element at once), each
// enum choice, both bools: each alone, the rest at their defaults. A value
// may be refused only as a clash with another parameter that a range cannot
// say (lattice: v_max >= u_max * tau): by std::invalid_argument naming a key
// of the schema, so the user knows what to change; the refusals are listed.
std::string range_ends_configure(ConformanceSubject& s) {
  const Params base = s.params();
  std::vector<std::pair<std::string, ParamValue>> tries;
  for (const auto& p : s.schema().specs()) {
    if (p.type == ParamType::Int || p.type == ParamType::Double) {
      for (const auto& end : {p.min, p.max})
        if (end) tries.emplace_back(p.name, p.type == ParamType::Int ? ParamValue(static_cast<int64_t>(*end)) : ParamValue(*end));
    } else if (p.type == ParamType::Vector) {
      const size_t n = p.size ? *p.size : (p.required ? 1 : std::get<std::vector<double>>(p.default_value).size());
      for (const auto& end : {p.min, p.max})
        if (end) tries.emplace_back(p.name, std::vector<double>(n, *end));
    } else if (p.type == ParamType::Enum) {
      for (const auto& c : p.choices) tries.emplace_back(p.name, c);
    } else if (p.type == ParamType::Bool) {
      tries.emplace_back(p.name, true);
      tries.emplace_back(p.name, false);
    }
  }
  auto names_a_key = [&](const std::string& msg) {
    for (const auto& p : s.schema().specs())
      if (std::regex_search(msg, std::regex("\\b" + p.name + "\\b"))) return true;
    return false;
  };
  std::string broken, clashes;
  int refused = 0;
  for (const auto& [key, value] : tries) {
    Params p;
    const std::string text = yaml_text(value);
    const auto m = s.admit(base, key, text, &p);
    if (!m.empty()) {
      broken += key + "=" + text + " refused by its own schema (" + m.front() + "); ";
      continue;
    }
    try {
      s.make<Plugin>(p);
    } catch (const std::invalid_argument& e) {
      if (names_a_key(e.what())) {
        ++refused;
        clashes += "; " + key + "=" + text + " clashes: " + e.what();
      } else {
        broken += key + "=" + text + ": refused without naming a parameter: " + e.what() + "; ";
      }
    } catch (const std::exception& e) {
      broken += key + "=" + text + ": " + e.what() + " (not std::invalid_argument); ";
    }
  }
  require(broken.empty(), "configure failed within the declared ranges: " + broken);
  return std::to_string(tries.size() - refused) + " of " + std::to_string(tries.size()) + " values configured" + clashes;
}

// One value the schema declares invalid, or "" when it declares none.
std::string bad_value(const ParamSpec& p) {
  std::ostringstream os;
  os << std::setprecision(17);
  switch (p.type) {
    case ParamType::Bool: return "maybe";
    case ParamType::Enum: return "no_such_choice";
    case ParamType::String: return "{not: a string}";
    case ParamType::Int:
    case ParamType::Double:
      if (p.max) os << *p.max + std::max(1.0, std::abs(*p.max));
      else if (p.min) os << *p.min - std::max(1.0, std::abs(*p.min));
      else os << "not_a_number";
      return os.str();
    case ParamType::Vector: {
      if (p.size) return yaml_text(std::vector<double>(*p.size + 1, p.min ? *p.min : (p.max ? *p.max : 0.0)));
      if (p.max) os << "[" << *p.max + std::max(1.0, std::abs(*p.max)) << "]";
      else if (p.min) os << "[" << *p.min - std::max(1.0, std::abs(*p.min)) << "]";
      else os << "[not_a_number]";
      return os.str();
    }
  }
  return "";
}

// A bad value is refused, by the schema before configure or by configure
// itself, with a message that names the key.
std::string bad_value_names_key(ConformanceSubject& s) {
  const Params base = s.params(false);
  std::string broken;
  int checked = 0;
  for (const auto& p : s.schema().specs()) {
    const std::string text = bad_value(p);
    Params with;
    const auto m = s.admit(base, p.name, text, &with);
    ++checked;
    if (!m.empty()) {
      if (m.front().find("'" + p.name + "'") == std::string::npos)
        broken += p.name + "=" + text + " refused without naming the key: " + m.front() + "; ";
      continue;
    }
    try {
      s.params();  // configure only with every required key set
      s.make<Plugin>(with);
      broken += p.name + "=" + text + " was accepted; ";
    } catch (const std::exception& e) {
      if (std::string(e.what()).find(p.name) == std::string::npos)
        broken += p.name + "=" + text + ": configure's message does not name the key: " + e.what() + "; ";
    }
  }
  require(broken.empty(), broken);
  return std::to_string(checked) + " bad values refused";
}

// activate() and deactivate() twice each, and deactivate() without activate().
std::string lifecycle_idempotent(ConformanceSubject& s) {
  auto p = s.make<Plugin>();
  p->activate();
  p->activate();
  p->deactivate();
  p->deactivate();
  auto q = s.make<Plugin>();
  q->deactivate();
  return "";
}

void require_json_object(const Json& j, const std::string& when) {
  require(j.is_object(), "report() " + when + " is a JSON " + std::string(j.type_name()) + ", not an object");
  std::string text;
  try {
    text = j.dump();
  } catch (const std::exception& e) {
    fail("report() " + when + " cannot be written as JSON: " + e.what());
  }
  require(Json::parse(text) == j, "report() " + when + " does not read back as written (NaN or infinity in it?): " +
                                      text.substr(0, 200));
}

std::string report_is_json(ConformanceSubject& s) {
  auto p = s.make<Plugin>();
  require_json_object(p->report(), "after configure()");
  p->activate();
  require_json_object(p->report(), "after activate()");
  p->deactivate();
  require_json_object(p->report(), "after deactivate()");
  return "";
}

}  // namespace

void add_plugin_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"plugin.descriptor.valid", "the descriptor names a slot, a lower-case name, a semantic version, a description; "
                 "the schema's keys are unique words with docs and defaults of their type within their range", true,
                 descriptor_valid});
  out.push_back({"plugin.defaults.validate", "every default passes the plugin's own schema and the defaults configure", true,
                 defaults_validate});
  out.push_back({"plugin.params.range_ends_configure",
                 "each parameter at either end of its range (each enum choice, each bool) configures, or is refused "
                 "as a clash with another key, naming it", true,
                 range_ends_configure});
  out.push_back({"plugin.params.bad_value_names_key",
                 "a value outside the schema is refused, before or by configure(), with a message naming the key", true,
                 bad_value_names_key});
  out.push_back({"plugin.lifecycle.idempotent",
                 "activate() and deactivate() may each be called twice, deactivate() without activate()", true,
                 lifecycle_idempotent});
  out.push_back({"plugin.report.json", "report() is a JSON object that is written and read back unchanged", true,
                 report_is_json});
}

}  // namespace kestrel::testing
