// PCD and PLY scans through pcl::io, as untyped PCLPointCloud2 so that any
// field layout reads (Ouster's uint32 `t`, Velodyne's float `time`, Hesai's
// double `timestamp`) without a point type per sensor. The only PCL
// translation unit of kestrel_scanio.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "kestrel/declared_size.hpp"
#include "scan_file.hpp"

namespace kestrel::scanio {

namespace {
using Field = pcl::PCLPointField;

const Field* find_field(const pcl::PCLPointCloud2& c, const char* name) {
  for (const Field& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

template <class T>
double load_as(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

// PCL >= 1.12 adds 64-bit integers; the numbers are fixed by the PCD format.
constexpr uint8_t kInt64 = 9, kUint64 = 10;

double value(const uint8_t* p, uint8_t datatype) {
  switch (datatype) {
    case Field::INT8: return load_as<int8_t>(p);
    case Field::UINT8: return load_as<uint8_t>(p);
    case Field::INT16: return load_as<int16_t>(p);
    case Field::UINT16: return load_as<uint16_t>(p);
    case Field::INT32: return load_as<int32_t>(p);
    case Field::UINT32: return load_as<uint32_t>(p);
    case Field::FLOAT32: return load_as<float>(p);
    case Field::FLOAT64: return load_as<double>(p);
    case kInt64: return load_as<int64_t>(p);
    default: return load_as<uint64_t>(p);  // kUint64: fields() admits no other
  }
}

size_t value_bytes(uint8_t datatype) {
  switch (datatype) {
    case Field::INT8: case Field::UINT8: return 1;
    case Field::INT16: case Field::UINT16: return 2;
    case Field::INT32: case Field::UINT32: case Field::FLOAT32: return 4;
    case Field::FLOAT64: case kInt64: case kUint64: return 8;
    default: return 0;
  }
}

// A field read must lie inside its point. PCL passes on what a header
// says: an unknown TYPE (datatype 0) or an offset past point_step read
// beyond the data (found by fuzzing).
const Field* readable(const Field* f, const pcl::PCLPointCloud2& c, const std::string& path) {
  if (!f) return f;
  const size_t bytes = value_bytes(f->datatype);
  if (bytes == 0)
    throw std::runtime_error("scan file '" + path + "': field '" + f->name + "' has an unknown type (datatype " +
                             std::to_string(f->datatype) + ")");
  if (size_t(f->offset) + bytes > c.point_step)
    throw std::runtime_error("scan file '" + path + "': field '" + f->name + "' (" + std::to_string(bytes) +
                             " bytes at byte " + std::to_string(f->offset) + ") lies outside its point's " +
                             std::to_string(c.point_step) + " bytes");
  return f;
}

// Binary PCD or PLY (not ASCII: a map of a million voxels stays small and quick).
void save(const std::string& path, const pcl::PCLPointCloud2& c, ScanFormat format, const char* what) {
  const int rc = format == ScanFormat::Pcd
                     ? pcl::io::savePCDFile(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), true)
                     : pcl::io::savePLYFile(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), true,
                                            false);
  if (rc < 0) throw std::runtime_error(std::string("cannot write ") + what + " '" + path + "'");
}

bool is_integer(uint8_t datatype) { return datatype != Field::FLOAT32 && datatype != Field::FLOAT64; }

Field make_field(const char* name, uint32_t offset, uint8_t type) {
  Field f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}
// PCL's readers throw standard exceptions of their own on some malformed
// headers (std::out_of_range for a DATA line without its value: found by
// fuzzing); they become this reader's error naming the file.
template <class F>
int pcl_call(const std::string& path, ScanFormat format, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw std::runtime_error("scan file '" + path + "': PCL could not read it as " + to_string(format) + " (" +
                             e.what() + ")");
  }
}
}  // namespace

CloudFile read_pcl_cloud(const std::string& path, ScanFormat format) {
  if (!std::ifstream(path)) throw std::runtime_error("scan file '" + path + "' cannot be opened");
  if (format == ScanFormat::Pcd) check_pcd_size(path, "scan file");
  else check_ply_size(path, "scan file");
  pcl::PCLPointCloud2 c;
  if (format == ScanFormat::Pcd) {
    // PCL 1.13 crashes reading the data of a file whose header it could not
    // make sense of, so the header is checked on its own first.
    pcl::PCDReader reader;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_idx = 0;
    if (pcl_call(path, format, [&] { return reader.readHeader(path, c, origin, orientation, version, data_type, data_idx); }) < 0 ||
        c.fields.empty())
      throw std::runtime_error("scan file '" + path + "': PCL could not read it as pcd (malformed header)");
    if (static_cast<size_t>(c.width) * c.height == 0) throw std::runtime_error("scan file '" + path + "': no points");
  }
  const int rc = pcl_call(path, format, [&] {
    return format == ScanFormat::Pcd ? pcl::io::loadPCDFile(path, c) : pcl::io::loadPLYFile(path, c);
  });
  if (rc < 0)
    throw std::runtime_error("scan file '" + path + "': PCL could not read it as " + to_string(format) +
                             " (malformed header or truncated data)");
  if (c.is_bigendian) throw std::runtime_error("scan file '" + path + "': big-endian data is not supported");
  const Field* fx = readable(find_field(c, "x"), c, path);
  const Field* fy = readable(find_field(c, "y"), c, path);
  const Field* fz = readable(find_field(c, "z"), c, path);
  if (!fx || !fy || !fz) throw std::runtime_error("scan file '" + path + "': no x, y, z fields");
  const Field* fi = readable(find_field(c, "intensity"), c, path);
  const Field* fr = readable(find_field(c, "ring"), c, path);
  CloudFile out;
  const Field* ft = nullptr;
  for (const char* name : {"t", "time", "timestamp"})
    if ((ft = readable(find_field(c, name), c, path))) {
      out.time_field = name;
      break;
    }
  // Integer time fields count nanoseconds (Ouster's `t`), floating ones seconds.
  const double time_scale = ft && is_integer(ft->datatype) ? 1e-9 : 1.0;
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (c.data.size() < n * c.point_step) throw std::runtime_error("scan file '" + path + "': truncated point data");
  out.points.resize(n);
  if (ft) out.time.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = c.data.data() + i * c.point_step;
    LidarPoint& lp = out.points[i];
    lp.x = static_cast<float>(value(p + fx->offset, fx->datatype));
    lp.y = static_cast<float>(value(p + fy->offset, fy->datatype));
    lp.z = static_cast<float>(value(p + fz->offset, fz->datatype));
    if (fi) lp.intensity = static_cast<float>(value(p + fi->offset, fi->datatype));
    if (fr) {
      // Converting a value outside uint16 is undefined behaviour (found by fuzzing: ring -2).
      const double ring = value(p + fr->offset, fr->datatype);
      if (!(ring >= 0 && ring <= 65535))
        throw std::runtime_error("scan file '" + path + "': point " + std::to_string(i) + " has ring " +
                                 std::to_string(ring) + " (0 to 65535)");
      lp.ring = static_cast<uint16_t>(ring);
    }
    if (ft) out.time[i] = value(p + ft->offset, ft->datatype) * time_scale;
  }
  return out;
}

void write_pcl_cloud(const std::string& path, const Scan& scan, ScanFormat format) {
  pcl::PCLPointCloud2 c;
  c.fields = {make_field("x", 0, Field::FLOAT32),          make_field("y", 4, Field::FLOAT32),
              make_field("z", 8, Field::FLOAT32),          make_field("intensity", 12, Field::FLOAT32),
              make_field("time", 16, Field::FLOAT32),      make_field("ring", 20, Field::UINT16)};
  c.point_step = 22;
  c.width = static_cast<uint32_t>(scan.points.size());
  c.height = 1;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(c.row_step);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    uint8_t* d = c.data.data() + i * c.point_step;
    const float f[5] = {p.x, p.y, p.z, p.intensity, p.time};
    std::memcpy(d, f, sizeof(f));
    std::memcpy(d + 20, &p.ring, sizeof(uint16_t));
  }
  save(path, c, format, "scan file");
}

void write_pcl_points(const std::string& path, const std::vector<Vec3f>& points, ScanFormat format) {
  pcl::PCLPointCloud2 c;
  c.fields = {make_field("x", 0, Field::FLOAT32), make_field("y", 4, Field::FLOAT32), make_field("z", 8, Field::FLOAT32)};
  c.point_step = 12;
  c.width = static_cast<uint32_t>(points.size());
  c.height = 1;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(c.row_step);
  for (size_t i = 0; i < points.size(); ++i) std::memcpy(c.data.data() + i * c.point_step, points[i].data(), 12);
  save(path, c, format, "point file");
}

}  // namespace kestrel::scanio
