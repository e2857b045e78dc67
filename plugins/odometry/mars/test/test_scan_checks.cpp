#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "scan_checks.hpp"

using kestrel::LidarPoint;
using kestrel::Scan;
using kestrel::odom::check_scan;

namespace {
Scan small_scan(double stamp) {
  Scan s;
  s.stamp = stamp;
  s.seq = 7;
  for (int i = 0; i < 10; ++i) {
    LidarPoint p;
    p.x = 1.0f + i;
    p.time = 0.01f * i;
    s.points.push_back(p);
  }
  return s;
}
// The message must name the problem, not just fail.
void expect_message(const Scan& s, std::optional<double> prev, const std::string& fragment) {
  try {
    check_scan(s, prev);
    FAIL() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(ScanChecks, AcceptsValidScan) { EXPECT_NO_THROW(check_scan(small_scan(1.0), 0.9)); }

TEST(ScanChecks, RejectsEmptyScan) {
  Scan s = small_scan(1.0);
  s.points.clear();
  expect_message(s, std::nullopt, "no points");
}

TEST(ScanChecks, RejectsNaNPoint) {
  Scan s = small_scan(1.0);
  s.points[3].y = std::nanf("");
  expect_message(s, std::nullopt, "point 3 has a NaN");
}

TEST(ScanChecks, RejectsInfinitePoint) {
  Scan s = small_scan(1.0);
  s.points[0].z = INFINITY;
  expect_message(s, std::nullopt, "point 0");
}

TEST(ScanChecks, RejectsOutOfOrderStamp) { expect_message(small_scan(1.0), 1.5, "out of time order"); }

TEST(ScanChecks, RejectsRepeatedStamp) { expect_message(small_scan(1.0), 1.0, "not newer"); }

TEST(ScanChecks, RejectsPointTimeOutsideSweep) {
  Scan s = small_scan(1.0);
  s.points[5].time = 0.5f;
  expect_message(s, std::nullopt, "outside the sweep");
}

TEST(ScanChecks, RejectsNonPositivePeriod) {
  Scan s = small_scan(1.0);
  s.period = 0.0;
  expect_message(s, std::nullopt, "period");
}

// A sweep checked in blocks on a pool names the same point as one thread
// does: the first bad one, wherever the blocks' threads find theirs.
TEST(ScanChecks, PooledCheckNamesTheFirstBadPoint) {
  Scan s;
  s.stamp = 1.0;
  for (int i = 0; i < 100000; ++i) {
    LidarPoint p;
    p.x = 1.0f;
    p.time = 0.05f;
    s.points.push_back(p);
  }
  s.points[90000].z = std::nanf("");
  s.points[70001].time = 0.2f;
  s.points[70002].x = INFINITY;
  kestrel::WorkerPool pool(3);
  for (kestrel::WorkerPool* p : {static_cast<kestrel::WorkerPool*>(nullptr), &pool}) {
    try {
      check_scan(s, std::nullopt, p);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("point 70001 has time 0.2"), std::string::npos) << e.what();
    }
  }
  s.points[70001].time = 0.05f;
  s.points[70002].x = 1.0f;
  for (int run = 0; run < 20; ++run) {  // whichever thread finishes first
    try {
      check_scan(s, std::nullopt, &pool);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("point 90000 has a NaN"), std::string::npos) << e.what();
    }
  }
  s.points[90000].z = 0.0f;
  EXPECT_NO_THROW(check_scan(s, 0.5, &pool));
}
