// Scan files and sequences: every format round-trips points and per-point
// times; foreign layouts (Ouster's uint32 ns `t`, absolute `timestamp`, no
// time at all) read as documented; bad files fail naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "kestrel/recorder.hpp"
#include "recording_stream.hpp"
#include "sequence.hpp"

using namespace kestrel;
using namespace kestrel::scanio;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(KESTREL_BINARY_DIR) / "tests" / "scanio" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

Scan random_scan(uint64_t seed, double stamp = 12.5) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> pos(-30.f, 30.f), t(0.f, 0.1f), in(0.f, 255.f);
  Scan s;
  s.stamp = stamp;
  s.period = 0.1;
  for (int i = 0; i < 500; ++i) {
    LidarPoint p;
    p.x = pos(rng);
    p.y = pos(rng);
    p.z = pos(rng);
    p.time = t(rng);
    p.intensity = std::round(in(rng));
    p.ring = static_cast<uint16_t>(i % 128);
    s.points.push_back(p);
  }
  return s;
}

void expect_same_points(const Scan& a, const Scan& b, bool ring) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_FLOAT_EQ(a.points[i].x, b.points[i].x);
    EXPECT_FLOAT_EQ(a.points[i].y, b.points[i].y);
    EXPECT_FLOAT_EQ(a.points[i].z, b.points[i].z);
    EXPECT_NEAR(a.points[i].time, b.points[i].time, 1e-7);
    EXPECT_FLOAT_EQ(a.points[i].intensity, b.points[i].intensity);
    if (ring) {
      EXPECT_EQ(a.points[i].ring, b.points[i].ring);
    }
  }
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

bool throws_with(const std::function<void()>& f, const std::string& text) {
  try {
    f();
  } catch (const std::exception& e) {
    if (std::string(e.what()).find(text) != std::string::npos) return true;
    ADD_FAILURE() << "message '" << e.what() << "' lacks '" << text << "'";
    return false;
  }
  ADD_FAILURE() << "no exception";
  return false;
}
}  // namespace

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsPointsIntensityRingAndPerPointTime) {
  const std::string dir = temp_dir("roundtrip_" + GetParam());
  const Scan s = random_scan(3);
  const std::string path = dir + "/scan." + GetParam();
  write_scan(path, s, BinLayout::Xyzit);
  ReadOptions opt;
  opt.bin_layout = BinLayout::Xyzit;
  const Scan back = read_scan(path, opt, s.stamp);
  EXPECT_DOUBLE_EQ(back.stamp, s.stamp);
  expect_same_points(s, back, GetParam() != "bin");
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values("pcd", "ply", "bin"));

TEST(ScanFiles, KittiBinWithoutTimeIsTimedByAzimuth) {
  const std::string dir = temp_dir("kitti_bin");
  Scan s;
  for (int k = 0; k < 8; ++k) {
    LidarPoint p;
    const double a = 0.3 + 2 * M_PI * k / 8;
    p.x = static_cast<float>(10 * std::cos(a));
    p.y = static_cast<float>(10 * std::sin(a));
    s.points.push_back(p);
  }
  write_scan(dir + "/0.bin", s, BinLayout::Xyzi);
  ReadOptions opt;
  opt.period = 0.2;
  const Scan back = read_scan(dir + "/0.bin", opt, 5.0);
  ASSERT_EQ(back.points.size(), 8u);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(back.points[k].time, 0.2 * k / 8, 1e-6) << k;
}

TEST(ScanFiles, OusterNanosecondFieldAndAbsoluteTimestampsAreRelativeSeconds) {
  const std::string dir = temp_dir("foreign");
  write_text(dir + "/ouster.pcd",
             "VERSION 0.7\nFIELDS x y z t\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3 0\n4 5 6 50000000\n");
  const Scan o = read_scan(dir + "/ouster.pcd", ReadOptions{});
  ASSERT_EQ(o.points.size(), 2u);
  EXPECT_NEAR(o.points[1].time, 0.05, 1e-7);
  write_text(dir + "/hesai.pcd",
             "VERSION 0.7\nFIELDS x y z timestamp\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3 1700000000.02\n4 5 6 1700000000.00\nnan nan nan 0\n");
  const Scan h = read_scan(dir + "/hesai.pcd", ReadOptions{});
  ASSERT_EQ(h.points.size(), 2u);  // the NaN return is dropped
  EXPECT_NEAR(h.stamp, 1700000000.0, 1e-6);
  EXPECT_NEAR(h.points[0].time, 0.02, 1e-5);
  EXPECT_NEAR(h.points[1].time, 0.0, 1e-6);
}

TEST(ScanFiles, BadFilesNameTheFileAndTheProblem) {
  const std::string dir = temp_dir("bad");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/missing.pcd", ReadOptions{}); }, "missing.pcd' cannot be opened"));
  write_text(dir + "/garbage.pcd", "this is not a point cloud\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/garbage.pcd", ReadOptions{}); }, "garbage.pcd': header has no 'DATA' line"));
  write_text(dir + "/odd.bin", "0123456789");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/odd.bin", ReadOptions{}); }, "not a multiple of 16"));
  write_text(dir + "/slow.pcd",
             "VERSION 0.7\nFIELDS x y z time\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3 0.5\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/slow.pcd", ReadOptions{}); }, "slow.pcd': point 0 has time = 0.5"));
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/a.xyz", ReadOptions{}); }, "unknown extension"));
}

// Issue 24: PCL allocates what a header declares (a PCD header of 10^9
// points is 12 GB inside readHeader()), so the claim is held against the
// file's size first and refused with the numbers.
TEST(ScanFiles, HeaderClaimingABillionPointsIsRefusedBeforeAllocating) {
  const std::string dir = temp_dir("huge");
  const std::string head = "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000000\n"
                           "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000000000\n";
  write_text(dir + "/binary.pcd", head + "DATA binary\n0123456789ab");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/binary.pcd", ReadOptions{}); },
                          "binary.pcd': PCD header declares 1000000000 points of 12 bytes (12000000000 bytes), but "
                          "only 12 bytes follow it"));
  write_text(dir + "/ascii.pcd", head + "DATA ascii\n1 2 3\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/ascii.pcd", ReadOptions{}); },
                          "ascii.pcd': PCD header declares 1000000000 points of 3 values, but only 6 bytes follow it"));
  write_text(dir + "/vertices.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                                    "property float x\nproperty float y\nproperty float z\nend_header\n0123456789ab");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/vertices.ply", ReadOptions{}); },
                          "vertices.ply': PLY header declares 1000000000 'vertex' entries of at least 12 bytes, but "
                          "only 12 bytes follow it"));
  // Found by fuzzing (tests/fuzz/pcd): PCL sized a point by a COUNT of 10^18
  // before it looked at an unknown DATA.
  write_text(dir + "/data.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1000000000000000000\n"
                                "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA bin]ry\n0123456789ab");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/data.pcd", ReadOptions{}); },
                          "data.pcd': PCD header's DATA is 'bin]ry' (ascii, binary or binary_compressed)"));
  // Found by fuzzing: PCL read "DATA.7" as a DATA line without its value and
  // threw std::out_of_range; the header is read by PCL's prefixes now.
  write_text(dir + "/prefix.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA.7\n1 2 3\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/prefix.pcd", ReadOptions{}); },
                          "prefix.pcd': PCD header's DATA is '' (ascii, binary or binary_compressed)"));
}

// Found by fuzzing (tests/fuzz/pcd): a ring of -2 was converted to uint16
// (undefined behaviour).
TEST(ScanFiles, RingOutsideUint16IsAnError) {
  const std::string dir = temp_dir("ring");
  write_text(dir + "/r.pcd", "VERSION .7\nFIELDS x y z ring\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 1\n"
                             "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3 -2\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/r.pcd", ReadOptions{}); }, "r.pcd': point 0 has ring -2.000000 (0 to 65535)"));
}

// Found by fuzzing (tests/fuzz/pcd): a field of unknown TYPE was read as 8
// bytes, past the end of the point data, and crashed PCL's binary reader;
// it is refused with the header now (and pcl_formats.cpp checks each field
// it reads lies inside its point).
TEST(ScanFiles, FieldOfUnknownTypeIsAnErrorNotAnOverread) {
  const std::string dir = temp_dir("unknown_type");
  write_text(dir + "/g.pcd", "VERSION .7\nFIELDS x y z time\nSIZE 4 4 4 4\nTYPE F F F G\nCOUNT 1 1 1 1\nWIDTH 1\n"
                             "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3 0\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/g.pcd", ReadOptions{}); },
                          "g.pcd': PCD field 'time' has TYPE G of SIZE 4 (I or U of 1, 2, 4, 8 bytes, F of 4 or 8)"));
}

// Found by fuzzing (tests/fuzz/ply, tests/fuzz/known_crashes): a header
// keyword wrapped in form feeds passed the header check, which reads them as
// blanks, and PCL's PLY parser asserted on it: the process aborted. A
// header with a control character is refused first, naming its line.
TEST(ScanFiles, HeaderWithAControlCharacterIsRefusedNotAborted) {
  const std::string dir = temp_dir("control_char");
  write_text(dir + "/ff.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                              "\f\fobj_info\f\f\nproperty float y\nproperty float z\nend_header\n" +
                                  std::string(24, '\0'));
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/ff.ply", ReadOptions{}); },
                          "ff.ply': header line 5 holds the control character 0x0c (a header is text)"));
  write_text(dir + "/nul.pcd", "VERSION .7\nFIELDS x y z" + std::string(1, '\0') + "\nSIZE 4 4 4\n");
  EXPECT_TRUE(throws_with([&] { read_scan(dir + "/nul.pcd", ReadOptions{}); },
                          "nul.pcd': header line 2 holds the control character 0x00"));
  // CRLF line ends and tabs are text.
  write_text(dir + "/crlf.pcd", "VERSION .7\r\nFIELDS x\ty z\r\nSIZE 4 4 4\r\nTYPE F F F\r\nCOUNT 1 1 1\r\nWIDTH 1\r\n"
                                "HEIGHT 1\r\nVIEWPOINT 0 0 0 1 0 0 0\r\nPOINTS 1\r\nDATA ascii\r\n1 2 3\r\n");
  EXPECT_EQ(read_scan(dir + "/crlf.pcd", ReadOptions{}).points.size(), 1u);
}

TEST(ScanSequence, WriterAndReaderAgreeOnStampsExtrinsicAndPoints) {
  const std::string dir = temp_dir("sequence");
  SequenceMeta meta;
  meta.period = 0.1;
  meta.bin_layout = BinLayout::Xyzit;
  meta.lidar_extrinsic.translation() = Vec3(0.05, 0, -0.12);
  meta.lidar_extrinsic.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  SequenceWriter w(dir, ScanFormat::Bin, meta);
  std::vector<Scan> scans;
  for (int k = 0; k < 3; ++k) {
    scans.push_back(random_scan(10 + k, 100.0 + 0.1 * k));
    w.write(scans.back());
  }
  w.finish();
  const ScanSequence seq(dir);
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_EQ(seq.format(), ScanFormat::Bin);
  EXPECT_EQ(seq.meta().bin_layout, BinLayout::Xyzit);
  EXPECT_TRUE(seq.meta().lidar_extrinsic.isApprox(meta.lidar_extrinsic, 1e-9));
  for (size_t k = 0; k < 3; ++k) {
    const Scan s = seq.read(k);
    EXPECT_NEAR(s.stamp, scans[k].stamp, 1e-9);
    EXPECT_EQ(s.seq, k);
    expect_same_points(scans[k], s, false);
  }
}

TEST(ScanSequence, MismatchedTimesMixedFormatsAndEmptyFoldersAreErrors) {
  const std::string dir = temp_dir("seq_bad");
  EXPECT_TRUE(throws_with([&] { ScanSequence s(dir); }, "has no .pcd scan files"));
  write_scan(dir + "/000000.pcd", random_scan(1));
  write_scan(dir + "/000001.pcd", random_scan(2));
  write_text(dir + "/times.txt", "0.0\n");
  EXPECT_TRUE(throws_with([&] { ScanSequence s(dir); }, "has 1 stamps but"));
  write_text(dir + "/times.txt", "0.0\n0.1\n");
  EXPECT_EQ(ScanSequence(dir).size(), 2u);
  write_scan(dir + "/000002.ply", random_scan(3));
  EXPECT_TRUE(throws_with([&] { ScanSequence s(dir); }, "mixes scan formats"));
  EXPECT_TRUE(throws_with([&] { ScanSequence s(dir + "/nope"); }, "does not exist"));
}

TEST(RecordingScanReader, StreamsWhatTheRecorderWrote) {
  const std::string dir = temp_dir("recording");
  std::vector<Scan> scans;
  {
    Recorder rec(dir, 0.5, 1);
    for (int k = 0; k < 3; ++k) {
      Scan s = random_scan(20 + k, 1.0 + 0.1 * k);
      s.seq = static_cast<uint64_t>(k);
      rec.write_scan(s);
      scans.push_back(s);
    }
  }
  const std::vector<Scan> whole = read_scans(dir + "/scans.bin");
  RecordingScanReader r(dir + "/scans.bin");
  Scan s;
  size_t n = 0;
  while (r.next(&s)) {
    ASSERT_LT(n, whole.size());
    EXPECT_EQ(s.seq, whole[n].seq);
    EXPECT_DOUBLE_EQ(s.stamp, whole[n].stamp);
    ASSERT_EQ(s.points.size(), whole[n].points.size());
    for (size_t i = 0; i < s.points.size(); ++i) {
      EXPECT_EQ(s.points[i].x, whole[n].points[i].x);
      EXPECT_EQ(s.points[i].time, whole[n].points[i].time);
      EXPECT_EQ(s.points[i].ring, whole[n].points[i].ring);
    }
    // 2 mm quantisation of the recording.
    EXPECT_NEAR(s.points[7].y, scans[n].points[7].y, 1.01e-3);
    ++n;
  }
  EXPECT_EQ(n, 3u);
}
