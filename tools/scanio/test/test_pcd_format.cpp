// Kestrel's PCD reader (scans/pcd_format.cpp) against PCL's writer and
// reader: every DATA encoding PCL writes reads back to the values written,
// extra fields and COUNT > 1 fields are laid out as PCL lays them out, and
// a corrupt LZF stream or sizes that disagree are errors naming the file
// and where. On ../shared/real-lidar's files (when present) it must agree
// with PCL exactly.
#include <gtest/gtest.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "scan_file.hpp"

using namespace kestrel;
using namespace kestrel::scanio;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(KESTREL_BINARY_DIR) / "tests" / "pcd_format" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no exception";
}

#define EXPECT_REFUSED(path, text)                                   \
  do {                                                               \
    const std::string m = message_of([&] { read_pcd_cloud(path); }); \
    EXPECT_NE(m.find(text), std::string::npos) << m;                 \
    EXPECT_NE(m.find("'" + (path) + "'"), std::string::npos) << m;   \
  } while (0)

pcl::PointCloud<pcl::PointXYZI> random_xyzi(uint64_t seed, size_t n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> pos(-80.f, 80.f), in(0.f, 1.f);
  pcl::PointCloud<pcl::PointXYZI> c;
  for (size_t i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = pos(rng);
    p.y = pos(rng);
    p.z = pos(rng) / 8;
    p.intensity = in(rng);
    c.push_back(p);
  }
  return c;
}

// Point i of `got` against what PCL itself reads from the file: bit for bit.
void expect_as_pcl_reads(const std::string& path, const CloudFile& got) {
  pcl::PointCloud<pcl::PointXYZI> pcl_read;
  ASSERT_EQ(pcl::io::loadPCDFile(path, pcl_read), 0);
  ASSERT_EQ(got.points.size(), pcl_read.size());
  for (size_t i = 0; i < got.points.size(); ++i) {
    EXPECT_EQ(got.points[i].x, pcl_read[i].x) << i;
    EXPECT_EQ(got.points[i].y, pcl_read[i].y) << i;
    EXPECT_EQ(got.points[i].z, pcl_read[i].z) << i;
    EXPECT_EQ(got.points[i].intensity, pcl_read[i].intensity) << i;
  }
}

// PCD data is little-endian, as this machine.
std::string u32(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string f32(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

const std::string kXyzHeader = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
std::string points_header(int n, const char* data) {
  return kXyzHeader + "WIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(n) + "\nDATA " + data + "\n";
}

// Three points (1, 2, 3) as LZF by hand: each field's block is a literal
// float and a back reference 4 bytes back of 8 bytes, which overlaps what it
// writes (0xc0: length 6 + 2, then the distance - 1).
std::string three_points_lzf() {
  std::string s;
  for (float v : {1.f, 2.f, 3.f}) s += std::string(1, '\x03') + f32(v) + "\xc0\x03";
  return s;
}
}  // namespace

class PclWritten : public ::testing::TestWithParam<std::string> {};

TEST_P(PclWritten, ReadsBackWhatPclWroteAndAgreesWithPcl) {
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  const std::string dir = temp_dir("pcl_" + GetParam());
  const pcl::PointCloud<pcl::PointXYZI> c = random_xyzi(7, 3000);
  const std::string path = dir + "/c.pcd";
  const int rc = GetParam() == "ascii"    ? pcl::io::savePCDFileASCII(path, c)
                 : GetParam() == "binary" ? pcl::io::savePCDFileBinary(path, c)
                                          : pcl::io::savePCDFileBinaryCompressed(path, c);
  ASSERT_EQ(rc, 0);
  const CloudFile got = read_pcd_cloud(path);
  expect_as_pcl_reads(path, got);
  ASSERT_EQ(got.points.size(), c.size());
  EXPECT_TRUE(got.time.empty());
  for (size_t i = 0; i < c.size(); ++i) {
    if (GetParam() == "ascii") {  // PCL writes 8 significant digits
      EXPECT_NEAR(got.points[i].x, c[i].x, 1e-6 * 80) << i;
      EXPECT_NEAR(got.points[i].intensity, c[i].intensity, 1e-7) << i;
    } else {
      EXPECT_EQ(got.points[i].x, c[i].x) << i;
      EXPECT_EQ(got.points[i].y, c[i].y) << i;
      EXPECT_EQ(got.points[i].z, c[i].z) << i;
      EXPECT_EQ(got.points[i].intensity, c[i].intensity) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Data, PclWritten, ::testing::Values("ascii", "binary", "binary_compressed"));

// Fields a scan does not use, a field of three values, integer types of
// every size and two time fields (`t` wins, in nanoseconds), in each encoding.
TEST(PcdFormat, ExtraFieldsAndCountAboveOneAreLaidOutAsPclLaysThemOut) {
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  const std::string dir = temp_dir("extra_fields");
  pcl::PCLPointCloud2 c;
  auto field = [&](const char* name, uint32_t offset, uint8_t type, uint32_t count) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = count;
    c.fields.push_back(f);
  };
  using F = pcl::PCLPointField;
  field("normal", 0, F::FLOAT32, 3);   // 12 bytes
  field("x", 12, F::FLOAT64, 1);       // 8
  field("label", 20, F::INT8, 1);      // 1
  field("y", 21, F::INT16, 1);         // 2
  field("z", 23, F::FLOAT32, 1);       // 4
  field("ring", 27, F::UINT16, 1);     // 2
  field("intensity", 29, F::UINT8, 1); // 1
  field("t", 30, F::UINT32, 1);        // 4
  field("time", 34, F::FLOAT32, 1);    // 4
  field("hist", 38, F::UINT8, 5);      // 5
  c.point_step = 43;
  c.width = 50;
  c.height = 2;
  c.row_step = c.point_step * c.width;
  c.data.resize(size_t(c.row_step) * c.height);
  for (uint32_t i = 0; i < c.width * c.height; ++i) {
    uint8_t* p = c.data.data() + i * c.point_step;
    const float normal[3] = {0.f, 0.f, 1.f};
    const double x = 1.25 * i;
    const int8_t label = -3;
    const int16_t y = static_cast<int16_t>(-7 * int(i));
    const float z = 0.5f * i;
    const uint16_t ring = static_cast<uint16_t>(i % 64);
    const uint8_t intensity = static_cast<uint8_t>(i);
    const uint32_t t = 1000u * i;
    const float time = 9.f;
    std::memcpy(p, normal, 12);
    std::memcpy(p + 12, &x, 8);
    std::memcpy(p + 20, &label, 1);
    std::memcpy(p + 21, &y, 2);
    std::memcpy(p + 23, &z, 4);
    std::memcpy(p + 27, &ring, 2);
    std::memcpy(p + 29, &intensity, 1);
    std::memcpy(p + 30, &t, 4);
    std::memcpy(p + 34, &time, 4);
    std::memset(p + 38, 0xab, 5);
  }
  pcl::PCDWriter w;
  ASSERT_EQ(w.writeASCII(dir + "/ascii.pcd", c), 0);
  ASSERT_EQ(w.writeBinary(dir + "/binary.pcd", c), 0);
  ASSERT_EQ(w.writeBinaryCompressed(dir + "/compressed.pcd", c), 0);
  for (const char* name : {"ascii", "binary", "compressed"}) {
    SCOPED_TRACE(name);
    const CloudFile got = read_pcd_cloud(dir + "/" + name + ".pcd");
    ASSERT_EQ(got.points.size(), 100u);
    EXPECT_EQ(got.time_field, "t");
    for (uint32_t i = 0; i < 100; ++i) {
      EXPECT_EQ(got.points[i].x, float(1.25 * i)) << i;
      EXPECT_EQ(got.points[i].y, float(-7 * int(i))) << i;
      EXPECT_EQ(got.points[i].z, 0.5f * i) << i;
      EXPECT_EQ(got.points[i].ring, i % 64) << i;
      EXPECT_EQ(got.points[i].intensity, float(i)) << i;
      EXPECT_DOUBLE_EQ(got.time[i], 1e-6 * i) << i;
    }
  }
}

TEST(PcdFormat, HandWrittenLzfWithOverlappingReferencesReads) {
  const std::string dir = temp_dir("lzf");
  const std::string lzf = three_points_lzf();
  write_bytes(dir + "/ok.pcd", points_header(3, "binary_compressed") + u32(uint32_t(lzf.size())) + u32(36) + lzf);
  const CloudFile got = read_pcd_cloud(dir + "/ok.pcd");
  ASSERT_EQ(got.points.size(), 3u);
  for (const LidarPoint& p : got.points) {
    EXPECT_EQ(p.x, 1.f);
    EXPECT_EQ(p.y, 2.f);
    EXPECT_EQ(p.z, 3.f);
  }
}

TEST(PcdFormat, CorruptLzfIsAnErrorNamingTheByte) {
  const std::string dir = temp_dir("lzf_bad");
  const std::string head = points_header(3, "binary_compressed");
  const size_t data_at = head.size() + 8;
  auto file = [&](const std::string& name, const std::string& lzf) {
    write_bytes(dir + "/" + name, head + u32(uint32_t(lzf.size())) + u32(36) + lzf);
    return dir + "/" + name;
  };
  std::string lzf = three_points_lzf();
  lzf[5] = '\xe0';  // the first back reference, long now: 9 + 3 bytes, 1 byte back
  lzf[6] = '\x03';
  lzf.insert(7, "\x00", 1);
  EXPECT_REFUSED(file("long.pcd", lzf), "corrupt LZF data (binary_compressed, from byte " + std::to_string(data_at) +
                                            "): a back reference of 8 bytes goes past the 36 unpacked bytes at "
                                            "byte 20 of the compressed data");
  lzf = three_points_lzf();
  lzf[6] = '\x09';  // 10 bytes back after writing 4
  EXPECT_REFUSED(file("back.pcd", lzf), "a back reference reaches 10 bytes back, before the start of the output (4 bytes "
                                        "so far) at byte 5 of the compressed data");
  lzf = three_points_lzf();
  lzf[14] = '\x1f';  // the third literal run: 32 bytes, but 7 are left
  EXPECT_REFUSED(file("literal.pcd", lzf), "a literal run of 32 bytes is cut off at byte 14");
  lzf = three_points_lzf();
  lzf[19] = '\xe0';  // the last back reference: 9 + 3 bytes would pass the 36
  EXPECT_REFUSED(file("past.pcd", lzf + std::string(1, '\0')), "goes past the 36 unpacked bytes at byte 19");
  EXPECT_REFUSED(file("short.pcd", three_points_lzf().substr(0, 14)), "it unpacks to 24 bytes, not the 36 declared");
  EXPECT_REFUSED(file("cut.pcd", three_points_lzf().substr(0, 20)), "a back reference is cut off at byte 19");
}

TEST(PcdFormat, SizesThatDisagreeAreErrors) {
  const std::string dir = temp_dir("sizes");
  const std::string d = dir + "/";
  const std::string twelve = f32(1) + f32(2) + f32(3);
  // Padding after binary data is allowed: PCL's writer pads to a page.
  write_bytes(d + "padded.pcd", points_header(1, "binary") + twelve + std::string(100, '\0'));
  EXPECT_EQ(read_pcd_cloud(d + "padded.pcd").points.at(0).z, 3.f);
  write_bytes(d + "short.bin.pcd", points_header(2, "binary") + twelve + "x");
  EXPECT_REFUSED(d + "short.bin.pcd", "but only 13 bytes follow it");
  write_bytes(d + "points.pcd", kXyzHeader + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n" + std::string(40, '1') + "\n");
  EXPECT_REFUSED(d + "points.pcd", "header line 8: POINTS 3 but WIDTH x HEIGHT is 2 x 2 = 4");
  write_bytes(d + "fewer.pcd", points_header(3, "ascii") + "1 2 3\n\n4 5 6\n" + std::string(20, ' '));
  EXPECT_REFUSED(d + "fewer.pcd", "truncated point data: 2 of the header's 3 points");
  write_bytes(d + "more.pcd", points_header(1, "ascii") + "1 2 3\n4 5 6\n");
  EXPECT_REFUSED(d + "more.pcd", "line 12: more points than the 1 the header declares");
  write_bytes(d + "values.pcd", points_header(2, "ascii") + "1 2 3\n4 5\n");
  EXPECT_REFUSED(d + "values.pcd", "line 12: 2 values, but a point of the header's FIELDS has 3");
  write_bytes(d + "number.pcd", points_header(1, "ascii") + "1 2e 3\n");
  EXPECT_REFUSED(d + "number.pcd", "line 11: value 2 '2e' of field 'y' is not a number of its 4-byte float type");
  write_bytes(d + "count.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_REFUSED(d + "count.pcd", "2 COUNT values for 3 FIELDS");
  write_bytes(d + "zero.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_REFUSED(d + "zero.pcd", "header line 4: field 'z' has COUNT 0");
  write_bytes(d + "key.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTHS 1\nDATA ascii\n1 2 3\n");
  EXPECT_REFUSED(d + "key.pcd", "header line 4: unknown key 'WIDTHS'");
  // A uint8 field holds no 256 and no fraction.
  write_bytes(d + "u8.pcd", "FIELDS x y z i\nSIZE 4 4 4 1\nTYPE F F F U\nPOINTS 2\nDATA ascii\n1 2 3 255\n1 2 3 256\n");
  EXPECT_REFUSED(d + "u8.pcd", "line 7: value 4 '256' of field 'i' is not an integer of its 1-byte unsigned type");
  const std::string lzf = three_points_lzf();
  write_bytes(d + "padded_lzf.pcd", points_header(3, "binary_compressed") + u32(uint32_t(lzf.size())) + u32(36) + lzf + "xy");
  EXPECT_EQ(read_pcd_cloud(d + "padded_lzf.pcd").points.at(2).y, 2.f);
  write_bytes(d + "packed.pcd", points_header(3, "binary_compressed") + u32(30) + u32(36) + lzf);
  EXPECT_REFUSED(d + "packed.pcd", "claims 30 compressed bytes, but only 21 follow");
  write_bytes(d + "unpacked.pcd", points_header(3, "binary_compressed") + u32(uint32_t(lzf.size())) + u32(24) + lzf);
  EXPECT_REFUSED(d + "unpacked.pcd", "unpacks to 24 bytes");
  write_bytes(d + "nosizes.pcd", points_header(3, "binary_compressed") + "abc");
  EXPECT_REFUSED(d + "nosizes.pcd", "missing its sizes");
}

// ASCII as other writers write it: CRLF, tabs, a plus sign, nan for a missing
// return, and no WIDTH (an old file with POINTS only).
TEST(PcdFormat, AsciiVariantsRead) {
  const std::string dir = temp_dir("ascii");
  write_bytes(dir + "/v.pcd", "# a comment\r\nFIELDS x y z\r\nSIZE 4 4 8\r\nTYPE F F F\r\nPOINTS 2\r\nDATA ascii\r\n"
                              "+1.5\t-2 3e1\r\nnan nan nan\r\n\r\n");
  const CloudFile got = read_pcd_cloud(dir + "/v.pcd");
  ASSERT_EQ(got.points.size(), 2u);
  EXPECT_EQ(got.points[0].x, 1.5f);
  EXPECT_EQ(got.points[0].y, -2.f);
  EXPECT_EQ(got.points[0].z, 30.f);
  EXPECT_TRUE(std::isnan(got.points[1].x));
}

// ../shared/real-lidar's PCD files read as PCL reads them (skipped where the
// data is absent; it is never copied into the repository).
TEST(PcdFormat, AgreesWithPclOnRealFiles) {
  const fs::path root = fs::path(KESTREL_SOURCE_DIR) / ".." / "shared" / "real-lidar";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no ../shared/real-lidar beside the repository: test skipped";
  int files = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".pcd") continue;
    SCOPED_TRACE(e.path().string());
    const CloudFile got = read_pcd_cloud(e.path().string());
    pcl::PCLPointCloud2 c;
    ASSERT_EQ(pcl::io::loadPCDFile(e.path().string(), c), 0);
    ASSERT_EQ(got.points.size(), size_t(c.width) * c.height);
    std::vector<uint32_t> offset;
    for (const char* name : {"x", "y", "z"})
      for (const pcl::PCLPointField& f : c.fields)
        if (f.name == name) offset.push_back(f.offset);
    ASSERT_EQ(offset.size(), 3u);
    for (size_t i = 0; i < got.points.size(); ++i) {
      float v[3];
      for (int k = 0; k < 3; ++k) std::memcpy(&v[k], c.data.data() + i * c.point_step + offset[k], 4);
      ASSERT_EQ(got.points[i].x, v[0]) << i;
      ASSERT_EQ(got.points[i].y, v[1]) << i;
      ASSERT_EQ(got.points[i].z, v[2]) << i;
    }
    for (const pcl::PCLPointField& f : c.fields)
      if (f.name == "t") {
        ASSERT_EQ(got.time.size(), got.points.size());
        for (size_t i = 0; i < got.points.size(); ++i) {
          float t;
          std::memcpy(&t, c.data.data() + i * c.point_step + f.offset, 4);
          ASSERT_EQ(got.time[i], double(t)) << i;
        }
      }
    ++files;
  }
  if (files == 0) GTEST_SKIP() << "no .pcd files under " << root.string() << ": test skipped";
}
