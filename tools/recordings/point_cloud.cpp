#include "point_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "azimuth_times.hpp"

namespace kestrel::recordings {
namespace {

enum Datatype : uint8_t { kInt8 = 1, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

size_t datatype_size(uint8_t t) {
  switch (t) {
    case kInt8: case kUint8: return 1;
    case kInt16: case kUint16: return 2;
    case kInt32: case kUint32: case kFloat32: return 4;
    case kFloat64: return 8;
    default: return 0;
  }
}

const char* datatype_name(uint8_t t) {
  static const char* names[] = {"?", "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  return t <= kFloat64 ? names[t] : "?";
}

// One field of the layout, read from a point's bytes as a double.
struct FieldReader {
  const PointField* field = nullptr;
  bool swap = false;

  explicit operator bool() const { return field != nullptr; }
  uint8_t type() const { return field->datatype; }

  double read(const uint8_t* point) const {
    uint8_t b[8];
    const size_t n = datatype_size(field->datatype);
    std::memcpy(b, point + field->offset, n);
    if (swap) std::reverse(b, b + n);
    switch (field->datatype) {
      case kInt8: return static_cast<int8_t>(b[0]);
      case kUint8: return b[0];
      case kInt16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case kUint16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case kInt32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case kUint32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case kFloat32: { float v; std::memcpy(&v, b, 4); return v; }
      default: { double v; std::memcpy(&v, b, 8); return v; }
    }
  }
};

std::string layout_text(const PointCloudMessage& c) {
  std::string s;
  for (const PointField& f : c.fields)
    s += (s.empty() ? "" : ", ") + f.name + ":" + datatype_name(f.datatype) + "@" + std::to_string(f.offset);
  return s.empty() ? "no fields" : s;
}

FieldReader find(const PointCloudMessage& c, const std::string& name) {
  for (const PointField& f : c.fields) {
    if (f.name != name) continue;
    if (datatype_size(f.datatype) == 0)
      throw std::invalid_argument("point field '" + name + "' has unknown datatype " + std::to_string(f.datatype));
    if (f.offset + datatype_size(f.datatype) > c.point_step)
      throw std::invalid_argument("point field '" + name + "' at offset " + std::to_string(f.offset) +
                                  " ends past the point step of " + std::to_string(c.point_step) + " bytes");
    FieldReader r;
    r.field = &f;
    r.swap = c.is_bigendian;
    return r;
  }
  return {};
}

FieldReader coordinate(const PointCloudMessage& c, const std::string& name) {
  FieldReader r = find(c, name);
  if (!r || (r.type() != kFloat32 && r.type() != kFloat64))
    throw std::invalid_argument("unknown point layout: no float32 or float64 field '" + name + "' (the cloud has " +
                                layout_text(c) + ")");
  return r;
}

}  // namespace

const char* to_string(PointTimes t) {
  switch (t) {
    case PointTimes::RelativeNs: return "field 't' (ns after the header stamp)";
    case PointTimes::RelativeSeconds: return "field 'time' (s after the header stamp)";
    case PointTimes::Absolute: return "field 'timestamp' (absolute)";
    case PointTimes::Azimuth: return "azimuth (the cloud has no per-point time field)";
  }
  return "?";
}

CloudConversion cloud_to_scan(const PointCloudMessage& c, double sweep_period) {
  const FieldReader x = coordinate(c, "x"), y = coordinate(c, "y"), z = coordinate(c, "z");
  FieldReader intensity = find(c, "intensity");
  if (!intensity) intensity = find(c, "reflectivity");
  const FieldReader ring = find(c, "ring");
  CloudConversion out;
  FieldReader time = find(c, "t");
  out.times = PointTimes::RelativeNs;
  if (!time) {
    time = find(c, "time");
    out.times = PointTimes::RelativeSeconds;
  }
  if (!time) {
    time = find(c, "timestamp");
    out.times = PointTimes::Absolute;
  }
  if (!time) out.times = PointTimes::Azimuth;

  const size_t points = static_cast<size_t>(c.height) * c.width;
  if (c.point_step == 0) throw std::invalid_argument("point_step is 0");
  if (c.row_step < static_cast<uint64_t>(c.width) * c.point_step)
    throw std::invalid_argument("row_step " + std::to_string(c.row_step) + " is shorter than width " +
                                std::to_string(c.width) + " x point_step " + std::to_string(c.point_step));
  if (c.data_size < static_cast<uint64_t>(c.row_step) * c.height)
    throw std::invalid_argument("data holds " + std::to_string(c.data_size) + " bytes, the rows need " +
                                std::to_string(static_cast<uint64_t>(c.row_step) * c.height));

  // Each point's time relative to the header stamp first (absolute stamps
  // are made relative to it), then shifted so the earliest point is at 0.
  std::vector<double> rel;
  rel.reserve(points);
  out.scan.points.reserve(points);
  for (uint32_t row = 0; row < c.height; ++row)
    for (uint32_t col = 0; col < c.width; ++col) {
      const uint8_t* p = c.data + static_cast<size_t>(row) * c.row_step + static_cast<size_t>(col) * c.point_step;
      LidarPoint lp;
      lp.x = static_cast<float>(x.read(p));
      lp.y = static_cast<float>(y.read(p));
      lp.z = static_cast<float>(z.read(p));
      if (!std::isfinite(lp.x) || !std::isfinite(lp.y) || !std::isfinite(lp.z) ||
          (lp.x == 0 && lp.y == 0 && lp.z == 0)) {
        ++out.dropped;  // an organised cloud's missing return
        continue;
      }
      if (intensity) lp.intensity = static_cast<float>(intensity.read(p));
      if (ring) lp.ring = static_cast<uint16_t>(ring.read(p));
      else if (c.height > 1) lp.ring = static_cast<uint16_t>(row);
      lp.column = static_cast<uint16_t>(c.height > 1 ? col : 0);
      if (time) {
        const double v = time.read(p);
        double r = 0;
        if (out.times == PointTimes::RelativeNs) r = v * 1e-9;
        else if (out.times == PointTimes::RelativeSeconds) r = v;
        else r = (v > 1e12 ? v * 1e-9 : v) - c.stamp;
        if (!std::isfinite(r)) throw std::invalid_argument("point " + std::to_string(rel.size()) + " has a non-finite time");
        rel.push_back(r);
      }
      out.scan.points.push_back(lp);
    }
  out.scan.stamp = c.stamp;
  out.scan.period = sweep_period;
  if (out.scan.points.empty()) return out;
  if (time) {
    const auto [lo, hi] = std::minmax_element(rel.begin(), rel.end());
    out.scan.stamp = c.stamp + *lo;
    out.scan.period = std::max(sweep_period, *hi - *lo);
    for (size_t i = 0; i < rel.size(); ++i) out.scan.points[i].time = static_cast<float>(rel[i] - *lo);
  } else {
    const Rotation sense = rotation_from_order(out.scan.points);
    times_from_azimuth(&out.scan.points, sense, sweep_period);
    out.rotation_note = to_string(sense);
  }
  return out;
}

}  // namespace kestrel::recordings
