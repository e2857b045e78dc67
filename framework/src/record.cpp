// Records as plain data (record.hpp), made into JSON lines on the recorder's thread.
#include "kestrel/record.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

namespace kestrel {

using Json = nlohmann::json;

size_t RecordLayout::numbers() const {
  size_t n = 0;
  for (const RecordField& f : fields)
    if (f.kind != RecordField::Text) n += f.count;
  return n;
}

size_t RecordLayout::texts() const {
  return size_t(std::count_if(fields.begin(), fields.end(), [](const RecordField& f) { return f.kind == RecordField::Text; }));
}

void RecordTexts::assign(std::initializer_list<std::string_view> texts) {
  count_ = uint8_t(std::min(texts.size(), kMaxRecordTexts));
  size_t total = 0;
  auto it = texts.begin();
  for (size_t i = 0; i < count_; ++i, ++it) {
    offsets_[i] = uint32_t(total);
    total += it->size();
  }
  offsets_[count_] = uint32_t(total);
  char* out = inline_.data();
  spill_.clear();
  if (total > kInline) {
    spill_.resize(total);
    out = spill_.data();
  }
  it = texts.begin();
  for (size_t i = 0; i < count_; ++i, ++it)
    if (!it->empty()) std::memcpy(out + offsets_[i], it->data(), it->size());
}

std::string_view RecordTexts::operator[](size_t i) const {
  if (i >= count_) return {};
  const char* base = spill_.empty() ? inline_.data() : spill_.data();
  return {base + offsets_[i], size_t(offsets_[i + 1] - offsets_[i])};
}

std::string record_line(const RecordLayout& layout, double t, const double* v, const RecordTexts& texts) {
  Json j = Json::object();
  size_t text = 0;
  for (const RecordField& f : layout.fields) {
    if (f.kind == RecordField::Text) {
      j[f.name] = std::string(texts[text++]);
      continue;
    }
    auto one = [&](double x) -> Json {
      if (!std::isfinite(x)) return Json();
      if (f.kind == RecordField::Bool) return x != 0;
      if (f.kind == RecordField::Integer) return static_cast<int64_t>(x);
      return x;
    };
    if (f.count == 1) {
      j[f.name] = one(*v++);
    } else {
      Json a = Json::array();
      for (uint8_t i = 0; i < f.count; ++i) a.push_back(one(*v++));
      j[f.name] = std::move(a);
    }
  }
  j["t"] = t;
  j["ch"] = layout.channel;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace kestrel
