#include "point_records.hpp"

#include <cstring>
#include <stdexcept>

namespace kestrel::scanio {

namespace {

const RecordField* find_field(const PointRecords& r, const char* name) {
  for (const RecordField& f : r.fields)
    if (f.name == name) return &f;
  return nullptr;
}

template <class T>
double load_as(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double value(const uint8_t* p, const RecordField& f) {
  switch (f.kind) {
    case ScalarKind::Int:
      switch (f.size) {
        case 1: return load_as<int8_t>(p);
        case 2: return load_as<int16_t>(p);
        case 4: return load_as<int32_t>(p);
        default: return load_as<int64_t>(p);
      }
    case ScalarKind::Uint:
      switch (f.size) {
        case 1: return load_as<uint8_t>(p);
        case 2: return load_as<uint16_t>(p);
        case 4: return load_as<uint32_t>(p);
        default: return load_as<uint64_t>(p);
      }
    case ScalarKind::Float: break;
  }
  return f.size == 4 ? load_as<float>(p) : load_as<double>(p);
}

bool known_size(const RecordField& f) {
  if (f.kind == ScalarKind::Float) return f.size == 4 || f.size == 8;
  return f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
}

// A field read must lie inside its record: a header may say anything (an
// unknown TYPE or an offset past the record once read beyond the data,
// found by fuzzing).
const RecordField* readable(const RecordField* f, const PointRecords& r, const std::string& path) {
  if (!f) return f;
  if (!known_size(*f))
    throw std::runtime_error("scan file '" + path + "': field '" + f->name + "' has an unknown type (" +
                             std::to_string(f->size) + " bytes)");
  if (f->count == 0 || f->offset > r.point_step || f->size > r.point_step - f->offset)
    throw std::runtime_error("scan file '" + path + "': field '" + f->name + "' (" + std::to_string(f->size) +
                             " bytes at byte " + std::to_string(f->offset) + ", count " + std::to_string(f->count) +
                             ") lies outside its point's " + std::to_string(r.point_step) + " bytes");
  return f;
}

}  // namespace

CloudFile to_cloud_file(const PointRecords& r, const std::string& path) {
  const RecordField* fx = readable(find_field(r, "x"), r, path);
  const RecordField* fy = readable(find_field(r, "y"), r, path);
  const RecordField* fz = readable(find_field(r, "z"), r, path);
  if (!fx || !fy || !fz) throw std::runtime_error("scan file '" + path + "': no x, y, z fields");
  const RecordField* fi = readable(find_field(r, "intensity"), r, path);
  const RecordField* fr = readable(find_field(r, "ring"), r, path);
  CloudFile out;
  const RecordField* ft = nullptr;
  for (const char* name : {"t", "time", "timestamp"})
    if ((ft = readable(find_field(r, name), r, path))) {
      out.time_field = name;
      break;
    }
  // Integer time fields count nanoseconds (Ouster's `t`), floating ones seconds.
  const double time_scale = ft && ft->kind != ScalarKind::Float ? 1e-9 : 1.0;
  if (r.point_step == 0 || r.data.size() / r.point_step < r.points)
    throw std::runtime_error("scan file '" + path + "': truncated point data");
  const size_t n = r.points;
  out.points.resize(n);
  if (ft) out.time.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = r.data.data() + i * r.point_step;
    LidarPoint& lp = out.points[i];
    lp.x = static_cast<float>(value(p + fx->offset, *fx));
    lp.y = static_cast<float>(value(p + fy->offset, *fy));
    lp.z = static_cast<float>(value(p + fz->offset, *fz));
    if (fi) lp.intensity = static_cast<float>(value(p + fi->offset, *fi));
    if (fr) {
      // Converting a value outside uint16 is undefined behaviour (found by fuzzing: ring -2).
      const double ring = value(p + fr->offset, *fr);
      if (!(ring >= 0 && ring <= 65535))
        throw std::runtime_error("scan file '" + path + "': point " + std::to_string(i) + " has ring " +
                                 std::to_string(ring) + " (0 to 65535)");
      lp.ring = static_cast<uint16_t>(ring);
    }
    if (ft) out.time[i] = value(p + ft->offset, *ft) * time_scale;
  }
  return out;
}

}  // namespace kestrel::scanio
