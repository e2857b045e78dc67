#include "kestrel/params.hpp"

#include <set>

#include <mutex>

namespace kestrel {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "double";
    case ParamType::String: return "string";
    case ParamType::Vector: return "vector";
    case ParamType::Enum: return "enum";
  }
  return "?";
}

ParamSchema& ParamSchema::add(ParamSpec s) {
  if (find(s.name)) throw ParamError("parameter '" + s.name + "' declared twice");
  specs_.push_back(std::move(s));
  return *this;
}

ParamSchema& ParamSchema::add_bool(const std::string& name, bool def, const std::string& doc) {
  ParamSpec s;
  s.name = name; s.type = ParamType::Bool; s.default_value = def; s.doc = doc;
  return add(std::move(s));
}

ParamSchema& ParamSchema::add_int(const std::string& name, int64_t def, const std::string& unit,
                                  std::optional<double> min, std::optional<double> max, const std::string& doc) {
  ParamSpec s;
  s.name = name; s.type = ParamType::Int; s.default_value = def; s.unit = unit;
  s.min = min; s.max = max; s.doc = doc;
  return add(std::move(s));
}

ParamSchema& ParamSchema::add_double(const std::string& name, double def, const std::string& unit,
                                     std::optional<double> min, std::optional<double> max, const std::string& doc) {
  ParamSpec s;
  s.name = name; s.type = ParamType::Double; s.default_value = def; s.unit = unit;
  s.min = min; s.max = max; s.doc = doc;
  return add(std::move(s));
}

ParamSchema& ParamSchema::add_string(const std::string& name, const std::string& def, const std::string& doc) {
  ParamSpec s;
  s.name = name; s.type = ParamType::String; s.default_value = def; s.doc = doc;
  return add(std::move(s));
}

ParamSchema& ParamSchema::add_vector(const std::string& name, std::vector<double> def, const std::string& unit,
                                     std::optional<size_t> size, std::optional<double> min,
                                     std::optional<double> max, const std::string& doc) {
  ParamSpec s;
  s.name = name; s.type = ParamType::Vector; s.default_value = std::move(def); s.unit = unit;
  s.size = size; s.min = min; s.max = max; s.doc = doc;
  return add(std::move(s));
}

ParamSchema& ParamSchema::add_enum(const std::string& name, const std::string& def,
                                   std::vector<std::string> choices, const std::string& doc) {
  ParamSpec s;
  s.name = name; s.type = ParamType::Enum; s.default_value = def; s.choices = std::move(choices); s.doc = doc;
  return add(std::move(s));
}

ParamSchema& ParamSchema::required() {
  if (specs_.empty()) throw ParamError("required() before any parameter");
  specs_.back().required = true;
  return *this;
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

struct Params::ReadRecord {
  std::mutex mu;  // plugins read their params from their own threads
  std::set<std::string> keys;
};

void Params::set(const std::string& key, ParamValue v) {
  values_[key] = std::move(v);
  if (!read_) read_ = std::make_shared<ReadRecord>();
}

std::vector<std::string> Params::unread() const {
  std::vector<std::string> out;
  if (!read_) return out;
  std::lock_guard<std::mutex> lock(read_->mu);
  for (const auto& kv : values_)
    if (!read_->keys.count(kv.first)) out.push_back(kv.first);
  return out;
}

Params Params::defaults(const ParamSchema& schema) {
  Params p;
  for (const auto& s : schema.specs())
    if (!s.required) p.set(s.name, s.default_value);
  return p;
}

const ParamValue& Params::at(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw ParamError("parameter '" + key + "' was not declared in the plugin's schema");
  if (read_) {
    std::lock_guard<std::mutex> lock(read_->mu);
    read_->keys.insert(key);
  }
  return it->second;
}

bool Params::get_bool(const std::string& key) const {
  const auto& v = at(key);
  if (auto b = std::get_if<bool>(&v)) return *b;
  throw ParamError("parameter '" + key + "' is not a bool");
}

int64_t Params::get_int(const std::string& key) const {
  const auto& v = at(key);
  if (auto i = std::get_if<int64_t>(&v)) return *i;
  throw ParamError("parameter '" + key + "' is not an int");
}

double Params::get_double(const std::string& key) const {
  const auto& v = at(key);
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  throw ParamError("parameter '" + key + "' is not a number");
}

const std::string& Params::get_string(const std::string& key) const {
  const auto& v = at(key);
  if (auto s = std::get_if<std::string>(&v)) return *s;
  throw ParamError("parameter '" + key + "' is not a string");
}

const std::vector<double>& Params::get_vector(const std::string& key) const {
  const auto& v = at(key);
  if (auto s = std::get_if<std::vector<double>>(&v)) return *s;
  throw ParamError("parameter '" + key + "' is not a vector");
}

}  // namespace kestrel
