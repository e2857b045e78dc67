#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <thread>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include "kestrel/recorder.hpp"
#include "test_util.hpp"

using namespace kestrel;
using kestrel::test::TempDir;
using kestrel::test::read_file;

namespace {
Scan make_scan(uint64_t seq, int n) {
  Scan s;
  s.seq = seq;
  s.stamp = 0.1 * static_cast<double>(seq);
  for (int i = 0; i < n; ++i) {
    LidarPoint p;
    p.x = 0.01f * static_cast<float>(i);
    p.y = -12.345f;
    p.z = 3.0f;
    p.time = 0.1f * static_cast<float>(i) / static_cast<float>(n);
    p.ring = static_cast<uint16_t>(i % 128);
    p.column = static_cast<uint16_t>(i);
    s.points.push_back(p);
  }
  return s;
}
}  // namespace

TEST(Recorder, ScansRoundTripWithinQuantisation) {
  TempDir d;
  {
    Recorder r(d.path(), 0.5, 1);
    r.write_scan(make_scan(0, 1000));
    r.write_scan(make_scan(1, 10));
  }
  const auto scans = read_scans(d.path() + "/scans.bin");
  ASSERT_EQ(scans.size(), 2u);
  ASSERT_EQ(scans[0].points.size(), 1000u);
  const Scan ref = make_scan(0, 1000);
  for (size_t i = 0; i < ref.points.size(); ++i) {
    EXPECT_NEAR(scans[0].points[i].x, ref.points[i].x, kScanPosUnit);
    EXPECT_NEAR(scans[0].points[i].y, ref.points[i].y, kScanPosUnit);
    EXPECT_NEAR(scans[0].points[i].time, ref.points[i].time, kScanTimeUnit);
    EXPECT_EQ(scans[0].points[i].ring, ref.points[i].ring);
    EXPECT_EQ(scans[0].points[i].column, ref.points[i].column);
  }
  EXPECT_DOUBLE_EQ(scans[1].stamp, 0.1);
}

TEST(Recorder, DecimationKeepsEveryNthScan) {
  TempDir d;
  {
    Recorder r(d.path(), 0.5, 3);
    for (int i = 0; i < 7; ++i) r.write_scan(make_scan(static_cast<uint64_t>(i), 5));
  }
  const auto scans = read_scans(d.path() + "/scans.bin");
  ASSERT_EQ(scans.size(), 3u);
  EXPECT_EQ(scans[1].seq, 3u);
}

TEST(Recorder, TruncatedLastRecordIsDroppedNotFatal) {
  TempDir d;
  {
    Recorder r(d.path(), 0.5, 1);
    r.write_scan(make_scan(0, 100));
    r.write_scan(make_scan(1, 100));
  }
  const std::string f = d.path() + "/scans.bin";
  std::filesystem::resize_file(f, std::filesystem::file_size(f) - 50);
  EXPECT_EQ(read_scans(f).size(), 1u);
}

// A record's count is held against the file's size before its points are
// allocated: 0xffffffff points would be 48 GB for a 36-byte record.
TEST(Recorder, RecordClaimingMorePointsThanTheFileHoldsEndsItWithoutAllocating) {
  TempDir d;
  {
    Recorder r(d.path(), 0.5, 1);
    r.write_scan(make_scan(0, 10));
  }
  const std::string f = d.path() + "/scans.bin";
  std::string huge("KSCN\1\0\0\0", 8);
  huge += std::string(24, '\0') + std::string("\xff\xff\xff\xff", 4) + std::string(100, '\0');
  std::ofstream(f, std::ios::app | std::ios::binary) << huge;
  const auto scans = read_scans(f);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].points.size(), 10u);
}

TEST(Recorder, CorruptRecordNamesFileAndOffset) {
  TempDir d;
  const std::string f = d.write("scans.bin", "XXXXgarbagegarbagegarbagegarbagegarbage");
  try {
    read_scans(f);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt scan record at byte 0"), std::string::npos);
  }
}

TEST(Recorder, JsonLinesAreOnePerMessageAndNanBecomesNull) {
  TempDir d;
  {
    Recorder r(d.path(), 0.5, 0);
    r.write("state", 1.5, {{"p", {1, 2, 3}}});
    r.write("state", 1.6, {{"x", std::nan("")}});
  }
  std::ifstream in(d.path() + "/flight.jsonl");
  std::string l1, l2;
  std::getline(in, l1);
  std::getline(in, l2);
  EXPECT_EQ(Json::parse(l1)["ch"], "state");
  EXPECT_DOUBLE_EQ(Json::parse(l1)["t"].get<double>(), 1.5);
  EXPECT_TRUE(Json::parse(l2)["x"].is_null());
}

TEST(Recorder, FlushMakesDataVisibleWhileOpen) {
  TempDir d;
  Recorder r(d.path(), 0.5, 0);
  r.write("x", 0, {{"a", 1}});
  r.flush();
  EXPECT_GT(std::filesystem::file_size(d.path() + "/flight.jsonl"), 10u);
}

// A record made on the recorder's thread keeps its place among the others,
// and reads the state it captured, not what the caller changed afterwards.
TEST(Recorder, LaterRecordsKeepTheirPlaceAndTheirSnapshot) {
  TempDir d;
  {
    Recorder r(d.path(), 0.5, 0);
    auto snapshot = std::make_shared<const int>(7);
    r.write("a", 1.0, {{"k", 1}});
    r.write_later("map", 1.1, [snapshot] { return Json{{"v", *snapshot}}; });
    snapshot.reset();
    r.write("b", 1.2, {{"k", 2}});
  }
  std::ifstream in(d.path() + "/flight.jsonl");
  std::vector<Json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(Json::parse(l));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["ch"], "a");
  EXPECT_EQ(lines[1]["ch"], "map");
  EXPECT_EQ(lines[1]["v"], 7);
  EXPECT_DOUBLE_EQ(lines[1]["t"].get<double>(), 1.1);
  EXPECT_EQ(lines[2]["ch"], "b");
}

// A shared sweep is encoded on the recorder's thread into the same bytes.
TEST(Recorder, SharedScanIsRecordedAsACopiedOne) {
  TempDir a, b;
  const Scan s = make_scan(4, 500);
  {
    Recorder ra(a.path(), 0.5, 1), rb(b.path(), 0.5, 1);
    ra.write_scan(s);
    rb.write_scan(std::make_shared<const Scan>(s));
  }
  std::ifstream fa(a.path() + "/scans.bin", std::ios::binary), fb(b.path() + "/scans.bin", std::ios::binary);
  const std::string ba((std::istreambuf_iterator<char>(fa)), {}), bb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_GT(ba.size(), 500u * 12);
  EXPECT_EQ(ba, bb);
}

// The writer runs at the nice value asked for (the executive gives it its
// background threads' one, so that on two cores it yields to the flight),
// and what it has not written yet is only late, not lost.
TEST(Recorder, WriterRunsAtItsNiceValueAndLosesNothing) {
  auto my_nice = [] { return getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid))); };
  const int base = my_nice();
  TempDir d;
  int writer_nice = 99;
  {
    Recorder r(d.path(), 0.5, 1, 7);
    for (int k = 0; k < 200; ++k) r.write("state", 0.01 * k, {{"k", k}});
    r.write_later("map", 2.0, [&] {
      writer_nice = my_nice();
      return Json{{"count", 0}};
    });
    r.flush();
    EXPECT_EQ(writer_nice, std::min(19, base + 7));
    EXPECT_EQ(my_nice(), base);  // the caller's own is untouched
  }
  std::ifstream in(d.path() + "/flight.jsonl");
  const auto lines = std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
  EXPECT_EQ(lines, 201);
}

// ---- Plain records (record.hpp): what the control loop writes ----------------

namespace {
// Allocations made by this thread while counting is on: the loop's records
// must not allocate once the queue has grown to its working size.
thread_local bool counting = false;
thread_local size_t allocations = 0;

std::vector<Json> lines_of(const std::string& file) {
  std::ifstream in(file);
  std::vector<Json> out;
  for (std::string l; std::getline(in, l);) out.push_back(Json::parse(l));
  return out;
}

const RecordLayout kTestLayout{"probe",
                               {{"p", 3}, {"n", 1, RecordField::Integer}, {"ok", 1, RecordField::Bool},
                                {"status", 1, RecordField::Text}, {"x", 1}, {"why", 1, RecordField::Text}}};
const RecordLayout kTestTiming{"probe_time", {{"s", 1}}, /*timing=*/true};
}  // namespace

// The replacement pair below is malloc and free on purpose; GCC cannot see
// that operator new is replaced and warns at every inlined delete.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

// A plain record reads back as the JSON record it stands for, byte for byte
// (the recording's format does not depend on how the loop queued it).
TEST(RecorderRecords, APlainRecordIsTheSameLineAsItsJson) {
  TempDir plain, json;
  const double nan = std::nan("");
  {
    Recorder r(plain.path(), 60, 0);
    r.write_record(kTestLayout, 1.25, {1.5, -2, 3e-3, 42, 1, nan}, {"following", "a \"quoted\"\nline"});
  }
  {
    Recorder r(json.path(), 60, 0);
    r.write("probe", 1.25, {{"p", {1.5, -2.0, 3e-3}}, {"n", 42}, {"ok", true}, {"status", "following"}, {"x", nullptr},
                            {"why", "a \"quoted\"\nline"}});
  }
  EXPECT_EQ(read_file(plain.path() + "/flight.jsonl"), read_file(json.path() + "/flight.jsonl"));
  const auto lines = lines_of(plain.path() + "/flight.jsonl");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["why"], "a \"quoted\"\nline");
  EXPECT_TRUE(lines[0]["x"].is_null());
}

// A text longer than the record keeps in place is recorded whole, and the
// texts beside it too.
TEST(RecorderRecords, LongTextsAreKeptWhole) {
  TempDir d;
  const std::string long_msg(3 * RecordTexts::kInline, 'm');
  {
    Recorder r(d.path(), 60, 0);
    r.write_record(kTestLayout, 0, {0, 0, 0, 0, 0, 0}, {"s", long_msg});
    r.write_record(kTestLayout, 1, {0, 0, 0, 0, 0, 0}, {std::string(RecordTexts::kInline, 'a'), ""});
  }
  const auto lines = lines_of(d.path() + "/flight.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["status"], "s");
  EXPECT_EQ(lines[0]["why"], long_msg);
  EXPECT_EQ(lines[1]["status"], std::string(RecordTexts::kInline, 'a'));
  EXPECT_EQ(lines[1]["why"], "");
}

TEST(RecorderRecords, TimingRecordsGoToTheTimingFile) {
  TempDir d;
  {
    Recorder r(d.path(), 60, 0);
    r.write_record(kTestTiming, 2.0, {0.012});
    r.write_record(kTestLayout, 2.0, {0, 0, 0, 0, 0, 0}, {"a", "b"});
  }
  const auto timing = lines_of(d.path() + "/timing.jsonl"), flight = lines_of(d.path() + "/flight.jsonl");
  ASSERT_EQ(timing.size(), 1u);
  EXPECT_EQ(timing[0]["ch"], "probe_time");
  EXPECT_DOUBLE_EQ(timing[0]["s"].get<double>(), 0.012);
  ASSERT_EQ(flight.size(), 1u);
  EXPECT_EQ(flight[0]["ch"], "probe");
}

// Once both of the recorder's buffers have grown to a flush period's worth of
// records, queueing more allocates nothing on the caller's thread: the writer
// hands its emptied buffer back. JSON built by the watched thread is counted.
TEST(RecorderRecords, QueueingPlainRecordsAllocatesNothingOnceGrown) {
  TempDir d;
  Recorder r(d.path(), 60, 0);  // no timed flush in the test: only flush() swaps
  r.watch_thread(std::this_thread::get_id());
  auto burst = [&](int n) {
    for (int k = 0; k < n; ++k)
      r.write_record(kTestLayout, 0.01 * k, {1, 2, 3, double(k), 1, 0.5}, {"following", "goto 2/5 (3.0, 1.0, 1.5)"});
  };
  burst(1000);
  r.flush();
  burst(1000);
  r.flush();
  counting = true;
  allocations = 0;
  burst(1000);
  counting = false;
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(r.json_records_on_watched_thread(), 0u);
  r.write("x", 0, {{"a", 1}});
  r.write_timing("y", 0, {{"b", 2}});
  EXPECT_EQ(r.json_records_on_watched_thread(), 2u);
  r.flush();
  const auto lines = lines_of(d.path() + "/flight.jsonl");
  ASSERT_EQ(lines.size(), 3001u);
  EXPECT_EQ(lines[2999]["why"], "goto 2/5 (3.0, 1.0, 1.5)");
}
