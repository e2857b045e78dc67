#pragma once
// Parameter schemas (what a plugin declares) and parameter values (what it gets).
// A config is validated against the schemas before any plugin is built
// (see config.hpp); a plugin reads only keys it declared, already typed and
// range-checked.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace kestrel {

enum class ParamType { Bool, Int, Double, String, Vector, Enum };
const char* to_string(ParamType t);

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>>;

/// One declared parameter.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  ParamValue default_value = 0.0;
  std::string unit;                  ///< SI unit, "" if dimensionless
  std::optional<double> min, max;    ///< inclusive range (Int, Double, each Vector element)
  std::string doc;                   ///< one line
  std::vector<std::string> choices;  ///< Enum only
  bool required = false;             ///< no default: the config must set it
  std::optional<size_t> size;        ///< Vector only: exact length if set
};

/// The ordered list of a plugin's parameters, built fluently:
///   ParamSchema().add_double("tau", 0.5, "s", 0.05, 5.0, "primitive duration")
class ParamSchema {
 public:
  ParamSchema& add_bool(const std::string& name, bool def, const std::string& doc);
  ParamSchema& add_int(const std::string& name, int64_t def, const std::string& unit,
                       std::optional<double> min, std::optional<double> max, const std::string& doc);
  ParamSchema& add_double(const std::string& name, double def, const std::string& unit,
                          std::optional<double> min, std::optional<double> max, const std::string& doc);
  ParamSchema& add_string(const std::string& name, const std::string& def, const std::string& doc);
  ParamSchema& add_vector(const std::string& name, std::vector<double> def, const std::string& unit,
                          std::optional<size_t> size, std::optional<double> min, std::optional<double> max,
                          const std::string& doc);
  ParamSchema& add_enum(const std::string& name, const std::string& def, std::vector<std::string> choices,
                        const std::string& doc);
  /// Marks the last added parameter as required (no default applies).
  ParamSchema& required();

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  ParamSchema& add(ParamSpec s);
  std::vector<ParamSpec> specs_;
};

/// Thrown by Params getters for a key the plugin never declared: a plugin bug.
struct ParamError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Validated values for one plugin: every declared key is present (the
/// user's value or the schema's default).
class Params {
 public:
  Params() = default;
  /// Defaults of every parameter in the schema.
  static Params defaults(const ParamSchema& schema);

  void set(const std::string& key, ParamValue v);
  bool has(const std::string& key) const { return values_.count(key) != 0; }

  bool get_bool(const std::string& key) const;
  int64_t get_int(const std::string& key) const;
  double get_double(const std::string& key) const;  ///< also accepts an Int value
  const std::string& get_string(const std::string& key) const;  ///< String and Enum
  const std::vector<double>& get_vector(const std::string& key) const;

  const std::map<std::string, ParamValue>& values() const { return values_; }
  /// Keys no get_* has read, in this object or any copy of it (copies share
  /// the record): a documented, validated parameter that no code path reads
  /// is a lie to the user (issue 24), and the tests look for them.
  std::vector<std::string> unread() const;

 private:
  const ParamValue& at(const std::string& key) const;
  std::map<std::string, ParamValue> values_;
  struct ReadRecord;
  std::shared_ptr<ReadRecord> read_;  ///< created on first set(); shared by copies
};

}  // namespace kestrel
