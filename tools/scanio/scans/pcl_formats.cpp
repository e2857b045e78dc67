// PLY scans read, PCD and PLY written through pcl::io, as untyped
// PCLPointCloud2 so that any field layout reads (Ouster's uint32 `t`,
// Velodyne's float `time`, Hesai's double `timestamp`) without a point type
// per sensor. The only PCL translation unit of kestrel_scanio (PCD is read
// by pcd_format.cpp).
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "kestrel/declared_size.hpp"
#include "point_records.hpp"
#include "scan_file.hpp"

namespace kestrel::scanio {

namespace {
using Field = pcl::PCLPointField;

// PCL >= 1.12 adds 64-bit integers; the numbers are fixed by the PCD format.
constexpr uint8_t kInt64 = 9, kUint64 = 10;

// PCL's field as Kestrel's: a datatype PCL does not know is refused (found
// by fuzzing: read as 8 bytes past the point's end).
RecordField record_field(const Field& f, const std::string& path) {
  auto as = [&](ScalarKind kind, uint32_t size) { return RecordField{f.name, kind, size, f.count, f.offset}; };
  switch (f.datatype) {
    case Field::INT8: return as(ScalarKind::Int, 1);
    case Field::UINT8: return as(ScalarKind::Uint, 1);
    case Field::INT16: return as(ScalarKind::Int, 2);
    case Field::UINT16: return as(ScalarKind::Uint, 2);
    case Field::INT32: return as(ScalarKind::Int, 4);
    case Field::UINT32: return as(ScalarKind::Uint, 4);
    case Field::FLOAT32: return as(ScalarKind::Float, 4);
    case Field::FLOAT64: return as(ScalarKind::Float, 8);
    case kInt64: return as(ScalarKind::Int, 8);
    case kUint64: return as(ScalarKind::Uint, 8);
    default:
      throw std::runtime_error("scan file '" + path + "': field '" + f.name + "' has an unknown type (datatype " +
                               std::to_string(f.datatype) + ")");
  }
}

// Binary PCD or PLY (not ASCII: a map of a million voxels stays small and quick).
void save(const std::string& path, const pcl::PCLPointCloud2& c, ScanFormat format, const char* what) {
  const int rc = format == ScanFormat::Pcd
                     ? pcl::io::savePCDFile(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), true)
                     : pcl::io::savePLYFile(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), true,
                                            false);
  if (rc < 0) throw std::runtime_error(std::string("cannot write ") + what + " '" + path + "'");
}

Field make_field(const char* name, uint32_t offset, uint8_t type) {
  Field f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}
}  // namespace

CloudFile read_ply_cloud(const std::string& path) {
  if (!std::ifstream(path)) throw std::runtime_error("scan file '" + path + "' cannot be opened");
  check_ply_size(path, "scan file");
  pcl::PCLPointCloud2 c;
  int rc = -1;
  // PCL's reader throws standard exceptions of its own on some malformed
  // headers; they become this reader's error naming the file.
  try {
    rc = pcl::io::loadPLYFile(path, c);
  } catch (const std::exception& e) {
    throw std::runtime_error("scan file '" + path + "': PCL could not read it as ply (" + e.what() + ")");
  }
  if (rc < 0)
    throw std::runtime_error("scan file '" + path + "': PCL could not read it as ply (malformed header or truncated data)");
  if (c.is_bigendian) throw std::runtime_error("scan file '" + path + "': big-endian data is not supported");
  PointRecords r;
  for (const Field& f : c.fields) r.fields.push_back(record_field(f, path));
  r.point_step = c.point_step;
  r.points = static_cast<uint64_t>(c.width) * c.height;
  r.data = std::move(c.data);
  return to_cloud_file(r, path);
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
