#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "surfel_map.hpp"

using namespace kestrel;
using namespace kestrel::mars;

namespace {
GridSpec spec() {
  GridSpec g;
  g.levels = 3;
  g.coarsest_cell = 1.0;
  g.cells_per_axis = 32;  // level sides 32, 16, 8 m
  return g;
}
Scan random_scan(std::mt19937_64* rng, int n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  Scan s;
  s.period = 0.1;
  for (int i = 0; i < n; ++i) {
    LidarPoint p;
    p.x = static_cast<float>(u(*rng));
    p.y = static_cast<float>(u(*rng));
    p.z = static_cast<float>(0.2 * u(*rng));
    p.time = static_cast<float>(0.1 * i / n);
    s.points.push_back(p);
  }
  return s;
}
// Two builds gave the same surfels, bit for bit, in the same order.
void expect_identical(const std::vector<ScanSurfel>& a, const std::vector<ScanSurfel>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].mean, b[i].mean) << i;
    EXPECT_EQ(a[i].cov, b[i].cov) << i;
    EXPECT_EQ(a[i].match_cov, b[i].match_cov) << i;
    EXPECT_EQ(a[i].time, b[i].time) << i;
    EXPECT_EQ(a[i].level, b[i].level) << i;
    EXPECT_EQ(a[i].count, b[i].count) << i;
    EXPECT_EQ(a[i].segment, b[i].segment) << i;
  }
}
}  // namespace

TEST(Surfels, MeanAndCovarianceMatchDirectComputation) {
  std::mt19937_64 rng(1);
  const Scan scan = random_scan(&rng, 20000, 6.0);
  ScanSurfelBuilder builder(spec());
  const auto surfels = builder.build(scan, 1, 3);
  // Direct two-pass computation per (level, cell).
  std::map<std::tuple<int, int, int, int>, std::vector<Eigen::Vector3d>> cells;
  const GridSpec g = spec();
  for (const auto& p : scan.points) {
    const Eigen::Vector3d x(p.x, p.y, p.z);
    for (int l = 0; l < g.levels; ++l) {
      const double c = g.cell_size(l);
      if ((x.cwiseAbs().array() >= g.side(l) / 2).any()) break;
      cells[{l, (int)std::floor(x.x() / c), (int)std::floor(x.y() / c), (int)std::floor(x.z() / c)}].push_back(x);
    }
  }
  size_t expected = 0;
  for (const auto& kv : cells) expected += kv.second.size() >= 3 ? 1 : 0;
  ASSERT_EQ(surfels.size(), expected);
  for (const ScanSurfel& s : surfels) {
    const double c = g.cell_size(s.level);
    const auto& pts = cells.at({s.level, (int)std::floor(s.mean.x() / c), (int)std::floor(s.mean.y() / c),
                                (int)std::floor(s.mean.z() / c)});
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& x : pts) mean += x;
    mean /= pts.size();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& x : pts) cov += (x - mean) * (x - mean).transpose();
    cov /= pts.size();
    ASSERT_EQ(s.count, static_cast<int>(pts.size()));
    EXPECT_LT((s.mean - mean).norm(), 1e-9);
    EXPECT_LT((s.cov - cov).norm(), 1e-9);
  }
}

TEST(Surfels, FinerLevelsCoverHalfTheRegion) {
  Scan s;
  for (int i = 0; i < 10; ++i) {
    LidarPoint p;
    p.x = 6.0f + 0.01f * i;  // inside level 1 (|x| < 8) but outside level 2 (|x| < 4)
    p.y = 0.1f;
    p.z = 0.1f;
    s.points.push_back(p);
  }
  ScanSurfelBuilder b(spec());
  const auto surfels = b.build(s, 1, 3);
  ASSERT_EQ(surfels.size(), 2u);
  EXPECT_EQ(surfels[0].level + surfels[1].level, 1);  // levels 0 and 1 only
  EXPECT_DOUBLE_EQ(spec().cell_size(2), 0.25);
  EXPECT_DOUBLE_EQ(spec().side(2), 8.0);
}

TEST(Surfels, SegmentsSplitTheSweepInTime) {
  std::mt19937_64 rng(2);
  const Scan scan = random_scan(&rng, 5000, 3.0);
  ScanSurfelBuilder b(spec());
  const auto surfels = b.build(scan, 4, 3);
  int last = 0;
  for (const auto& s : surfels) {
    EXPECT_GE(s.segment, last);  // grouped by segment
    last = s.segment;
    EXPECT_GE(s.time, 0.025 * s.segment);
    EXPECT_LE(s.time, 0.025 * (s.segment + 1));
  }
  EXPECT_EQ(last, 3);
}

TEST(Surfels, RejectsInvalidGrid) {
  GridSpec g = spec();
  g.cells_per_axis = 31;
  EXPECT_THROW(ScanSurfelBuilder{g}, std::invalid_argument);
  g = spec();
  g.coarsest_cell = -1;
  EXPECT_THROW(ScanSurfelBuilder{g}, std::invalid_argument);
}

TEST(LocalMap, RemovingOldestKeyframeIsExact) {
  std::mt19937_64 rng(3);
  std::vector<std::vector<Eigen::Vector3f>> kfs;
  for (int k = 0; k < 4; ++k) {
    std::vector<Eigen::Vector3f> pts;
    const Scan s = random_scan(&rng, 8000, 3.0);
    for (const auto& p : s.points) pts.emplace_back(p.x, p.y, p.z);
    kfs.push_back(pts);
  }
  LocalSurfelMap rolling(spec(), 3, 5), fresh(spec(), 3, 5);
  for (const auto& kf : kfs) rolling.add_keyframe(kf, Eigen::Vector3d::Zero());
  for (int k = 1; k < 4; ++k) fresh.add_keyframe(kfs[k], Eigen::Vector3d::Zero());
  EXPECT_EQ(rolling.keyframes(), 3);
  EXPECT_EQ(rolling.valid_surfels(), fresh.valid_surfels());
  for (const auto& p : kfs[2]) {
    const Eigen::Vector3d q = p.cast<double>();
    for (int l = 0; l < 3; ++l) {
      const MapSurfel* a = rolling.nearest(l, q);
      const MapSurfel* b = fresh.nearest(l, q);
      ASSERT_EQ(a == nullptr, b == nullptr);
      if (!a) continue;
      EXPECT_LT((a->mean - b->mean).norm(), 1e-9);
      EXPECT_LT((a->cov - b->cov).norm(), 1e-9);
    }
  }
}

TEST(LocalMap, RecentresToStayEgocentric) {
  LocalSurfelMap map(spec(), 5, 5);
  std::vector<Eigen::Vector3f> pts(50, Eigen::Vector3f(1, 1, 1));
  map.add_keyframe(pts, Eigen::Vector3d::Zero());
  EXPECT_EQ(map.rebuilds(), 1);
  map.add_keyframe(pts, Eigen::Vector3d(1.5, 0, 0));  // within a quarter of the finest side (2 m)
  EXPECT_EQ(map.rebuilds(), 1);
  map.add_keyframe(pts, Eigen::Vector3d(3.2, 0, 0));
  EXPECT_EQ(map.rebuilds(), 2);
  EXPECT_NEAR(map.center().x(), 3.0, 1e-12);  // snapped to the coarsest cell
  ASSERT_NE(map.nearest(2, Eigen::Vector3d(1, 1, 1)), nullptr);  // the points survive the shift
}

TEST(LocalMap, NearestIgnoresFarSurfels) {
  LocalSurfelMap map(spec(), 5, 5);
  std::vector<Eigen::Vector3f> pts(50, Eigen::Vector3f(0.1f, 0.1f, 0.1f));
  map.add_keyframe(pts, Eigen::Vector3d::Zero());
  EXPECT_NE(map.nearest(2, Eigen::Vector3d(0.2, 0.1, 0.1)), nullptr);
  EXPECT_EQ(map.nearest(2, Eigen::Vector3d(1.5, 0.1, 0.1)), nullptr);
}

// A sweep whose points come in time order is built from runs of the scan
// itself; any other order is sorted by segment first (stably). Both give the
// same surfels, bit for bit, and a pool of threads changes nothing either.
TEST(Surfels, PointOrderAcrossSegmentsAndThreadsDoNotChangeTheSurfels) {
  std::mt19937_64 rng(5);
  const Scan in_order = random_scan(&rng, 40000, 7.0);  // times rise with the index
  // The same points, the segments' runs in reverse order (each run as it was).
  constexpr int kSegments = 16;
  Scan mixed = in_order;
  mixed.points.clear();
  const size_t n = in_order.points.size();
  for (int seg = kSegments - 1; seg >= 0; --seg)
    for (const LidarPoint& p : in_order.points)
      if (std::min(kSegments - 1, static_cast<int>(std::floor(p.time / in_order.period * kSegments))) == seg)
        mixed.points.push_back(p);
  ASSERT_EQ(mixed.points.size(), n);
  ASSERT_NE(mixed.points.front().time, in_order.points.front().time);
  ScanSurfelBuilder a(spec()), b(spec()), c(spec());
  WorkerPool pool(3);
  const auto sa = a.build(in_order, kSegments, 5);
  const auto sb = b.build(mixed, kSegments, 5);
  const auto sc = c.build(mixed, kSegments, 5, &pool);
  ASSERT_GT(sa.size(), 100u);
  // Within a segment the mixed scan keeps the points' order, so the sums are taken alike.
  expect_identical(sa, sb);
  expect_identical(sb, sc);
}

// Segments built ahead (while the sweep was fired, SweepStream) are taken as
// they are and the rest is built around them: the same surfels, bit for bit.
// A prefix the rest of the scan does not continue in order is ignored.
TEST(Surfels, PrebuiltSegmentsGiveTheSameSurfels) {
  std::mt19937_64 rng(9);
  const Scan scan = random_scan(&rng, 40000, 7.0);  // times rise with the index
  constexpr int kSegments = 16, kDone = 11;
  ScanSurfelBuilder whole(spec()), rest(spec());
  WorkerPool pool(2);
  const auto expected = whole.build(scan, kSegments, 5, &pool);
  // Segments [0, kDone) one by one, each with its own run of points.
  auto prebuild = [&](const Scan& s) {
    PrebuiltSegments pre;
    ScanSurfelBuilder::Scratch scratch;
    size_t begin = 0;
    for (int seg = 0; seg < kDone; ++seg) {
      size_t end = begin;
      while (end < s.points.size() && ScanSurfelBuilder::segment_of(s.points[end].time, s.period, kSegments) == seg)
        ++end;
      pre.surfels.emplace_back();
      rest.build_segment(s.points.data(), nullptr, static_cast<int>(begin), static_cast<int>(end), seg, 5, &scratch,
                         &pre.surfels.back());
      begin = end;
    }
    pre.segments = kDone;
    pre.points = begin;
    return pre;
  };
  PrebuiltSegments pre = prebuild(scan);
  ASSERT_GT(pre.points, scan.points.size() / 2);
  expect_identical(rest.build(scan, kSegments, 5, &pool, &pre), expected);
  // A point of a built segment after the prefix: the prefix was not the whole
  // segment, so it is ignored and everything is built (sorted) again.
  Scan late = scan;
  std::swap(late.points[pre.points - 10], late.points[pre.points + 10]);
  PrebuiltSegments stale = prebuild(scan);  // of the scan before the swap: claims the same prefix
  ScanSurfelBuilder fresh(spec());
  expect_identical(rest.build(late, kSegments, 5, &pool, &stale), fresh.build(late, kSegments, 5));
}
