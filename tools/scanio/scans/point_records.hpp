#pragma once
// Points as a PCD or PLY file lays them out: records of `point_step` bytes,
// one a point, each holding named fields of a scalar type. Both readers
// (pcd_format.cpp, and pcl_formats.cpp for PLY) bring their data into this
// form; to_cloud_file() picks out what a scan uses.
#include <cstdint>
#include <string>
#include <vector>

#include "scan_file.hpp"

namespace kestrel::scanio {

enum class ScalarKind { Int, Uint, Float };

struct RecordField {
  std::string name;
  ScalarKind kind = ScalarKind::Float;
  uint32_t size = 0;    ///< bytes of one value: 1, 2, 4 or 8 (Float: 4 or 8); 0 unknown
  uint64_t count = 1;   ///< values of the field in each point (only the first is read)
  uint64_t offset = 0;  ///< of its first value in the record
};

struct PointRecords {
  std::vector<RecordField> fields;
  uint64_t point_step = 0;    ///< bytes of one record
  uint64_t points = 0;        ///< records in `data`
  std::vector<uint8_t> data;  ///< points * point_step bytes, little-endian
};

/// x, y, z (required), intensity, ring and the first of the time fields `t`,
/// `time`, `timestamp` (an integer one counts nanoseconds, a floating one
/// seconds). Throws std::runtime_error "scan file '<path>': ..." for a
/// missing coordinate, a field read that would leave its record, data
/// shorter than the records, or a ring outside uint16.
CloudFile to_cloud_file(const PointRecords& records, const std::string& path);

}  // namespace kestrel::scanio
