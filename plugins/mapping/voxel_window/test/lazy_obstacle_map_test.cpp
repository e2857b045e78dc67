// The snapshot the mapping plugins hand out answers as the framework's k-d
// tree: the bucket grid (make_grid_obstacle_map) finds the same nearest
// centre, hence the same distance, near obstacles, far from them, outside
// the map and on an empty map; the lazily built snapshot does so also when
// several threads ask their first question at once.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "kestrel/obstacle_grid.hpp"
#include "kestrel/mapping/lazy_obstacle_map.hpp"

namespace {

using namespace kestrel;

std::vector<Vec3f> random_centres(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(-80, 80), uz(0, 30);
  std::vector<Vec3f> c(n);
  for (Vec3f& p : c) p = Vec3f((u(rng) + 0.5f) * 0.25f, (u(rng) + 0.5f) * 0.25f, (uz(rng) + 0.5f) * 0.25f);
  return c;
}

// Voxel centres on the faces of a few crates and a floor: obstacles as a
// voxel map reports them, with large empty spaces between.
std::vector<Vec3f> crate_centres(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(-100, 80), uz(0, 30), usz(2, 16);
  std::vector<Vec3f> c;
  for (int x = -100; x < 100; x += 3)
    for (int y = -100; y < 100; y += 3) c.emplace_back((x + 0.5f) * 0.25f, (y + 0.5f) * 0.25f, 0.125f);
  for (int k = 0; k < 12; ++k) {
    const int x0 = ux(rng), y0 = ux(rng), z0 = uz(rng), sx = usz(rng), sy = usz(rng), sz = usz(rng);
    for (int x = x0; x <= x0 + sx; ++x)
      for (int y = y0; y <= y0 + sy; ++y)
        for (int z = z0; z <= z0 + sz; ++z)
          if (x == x0 || x == x0 + sx || y == y0 || y == y0 + sy || z == z0 || z == z0 + sz)
            c.emplace_back((x + 0.5f) * 0.25f, (y + 0.5f) * 0.25f, (z + 0.5f) * 0.25f);
  }
  return c;
}

// Distances to the k-d tree's and to the grid's nearest centres are equal;
// the grid's centre is a map centre at that distance.
// The walk without AVX-512 (other CPUs) gives the very same answers.
void expect_same_answers(const std::vector<Vec3f>& centres, const std::vector<Vec3>& queries) {
  const ObstacleMapPtr kd = make_kdtree_obstacle_map(centres, 0.25, 1.0);
  const ObstacleMapPtr grid = make_grid_obstacle_map(centres, 0.25, 1.0);
  const ObstacleMapPtr portable = detail::make_portable_grid_obstacle_map(centres, 0.25, 1.0);
  EXPECT_EQ(grid->centres().size(), centres.size());
  EXPECT_DOUBLE_EQ(grid->stamp(), 1.0);
  for (const Vec3& p : queries) {
    ASSERT_EQ(portable->distance(p), grid->distance(p)) << "query " << p.transpose();
    Vec3 c1, c2;
    double d1, d2;
    ASSERT_TRUE(kd->nearest(p, &c1, &d1));
    ASSERT_TRUE(grid->nearest(p, &c2, &d2));
    // Equal up to float ties: two centres whose float squared distances tie.
    ASSERT_NEAR(d1, d2, 1e-6 * (1.0 + d1)) << "query " << p.transpose();
    ASSERT_EQ(grid->distance(p), d2);
    ASSERT_NEAR((p - c2).norm(), d2, 1e-12);
  }
}

TEST(GridObstacleMap, SameDistancesAsTheKdTreeNearAndFarFromObstacles) {
  const std::vector<Vec3f> c = crate_centres(3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(-25, 25), up(-1, 12), jitter(-0.6, 0.6);
  std::vector<Vec3> q;
  for (int i = 0; i < 4000; ++i) q.emplace_back(inside(rng), inside(rng), up(rng));  // anywhere in the map
  for (int i = 0; i < 4000; ++i) {  // next to obstacles, also on centres and voxel faces
    const Vec3 o = c[rng() % c.size()].cast<double>();
    q.push_back(i % 4 == 0 ? o : i % 4 == 1 ? o + Vec3(0.125, 0, 0) : o + Vec3(jitter(rng), jitter(rng), jitter(rng)));
  }
  expect_same_answers(c, q);
}

TEST(GridObstacleMap, SameDistancesAsTheKdTreeOutsideTheMap) {
  const std::vector<Vec3f> c = crate_centres(4);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> wide(-300, 300);
  std::vector<Vec3> q;
  for (int i = 0; i < 2000; ++i) q.emplace_back(wide(rng), wide(rng), wide(rng));  // mostly far outside
  for (int i = 0; i < 500; ++i) q.emplace_back(wide(rng) / 10, wide(rng) / 10, 20 + std::abs(wide(rng)) / 10);  // above
  q.emplace_back(1e4, -1e4, 5e3);
  expect_same_answers(c, q);
}

TEST(GridObstacleMap, SameDistancesAsTheKdTreeOnSparseAndTinyMaps) {
  // A few centres far apart: most queries are beyond the walk's reach and
  // take the exhaustive path; one centre; two centres at the same point.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-40, 40);
  std::vector<Vec3> q;
  for (int i = 0; i < 2000; ++i) q.emplace_back(u(rng), u(rng), u(rng) / 4);
  expect_same_answers({Vec3f(-30.125f, 2.375f, 1.125f), Vec3f(31.875f, -20.125f, 6.375f), Vec3f(0.125f, 0.125f, 0.125f)}, q);
  expect_same_answers({Vec3f(3.125f, -1.875f, 2.625f)}, q);
  expect_same_answers({Vec3f(1.125f, 1.125f, 1.125f), Vec3f(1.125f, 1.125f, 1.125f)}, q);
  expect_same_answers(random_centres(30000, 10), q);
}

TEST(GridObstacleMap, EmptyMapIsFreeEverywhereAndBadCentresAreRejected) {
  const ObstacleMapPtr grid = make_grid_obstacle_map({}, 0.25, 0.0);
  Vec3 c;
  double d;
  EXPECT_FALSE(grid->nearest(Vec3::Zero(), &c, &d));
  EXPECT_TRUE(std::isinf(grid->distance(Vec3(3, 4, 5))));
  EXPECT_THROW(make_grid_obstacle_map({Vec3f(0, 0, 0), Vec3f(NAN, 0, 0)}, 0.25, 0.0), std::invalid_argument);
}

TEST(LazyObstacleMap, AnswersExactlyAsTheGridAndTheKdTree) {
  const std::vector<Vec3f> c = random_centres(20000, 4);
  const ObstacleMapPtr ref = make_kdtree_obstacle_map(c, 0.25, 3.0);
  const ObstacleMapPtr grid = make_grid_obstacle_map(c, 0.25, 3.0);
  const mapping::LazyObstacleMap lazy(c, 0.25, 3.0);
  EXPECT_EQ(lazy.centres().size(), c.size());
  EXPECT_DOUBLE_EQ(lazy.stamp(), 3.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-30, 30);
  for (int i = 0; i < 5000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng) / 3);
    Vec3 c1, c2;
    double d1, d2;
    ASSERT_TRUE(ref->nearest(p, &c1, &d1));
    ASSERT_TRUE(lazy.nearest(p, &c2, &d2));
    ASSERT_NEAR(d1, d2, 1e-6 * (1.0 + d1));
    ASSERT_EQ(lazy.distance(p), grid->distance(p));
    // The nearest centre really is the nearest (brute force on a sample).
    if (i % 500 == 0) {
      for (const Vec3f& q : c) ASSERT_GE((q.cast<double>() - p).norm(), d2 - 1e-6);
    }
  }
}

TEST(LazyObstacleMap, EmptyMapIsFreeEverywhere) {
  const mapping::LazyObstacleMap lazy({}, 0.25, 0.0);
  Vec3 c;
  double d;
  EXPECT_FALSE(lazy.nearest(Vec3::Zero(), &c, &d));
  EXPECT_TRUE(std::isinf(lazy.distance(Vec3::Zero())));
}

TEST(LazyObstacleMap, ConcurrentFirstQueriesAgree) {
  const std::vector<Vec3f> c = random_centres(50000, 5);
  const ObstacleMapPtr ref = make_grid_obstacle_map(c, 0.25, 0.0);
  const auto lazy = std::make_shared<mapping::LazyObstacleMap>(c, 0.25, 0.0);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng(100 + t);
      std::uniform_real_distribution<double> u(-25, 25);
      for (int i = 0; i < 2000; ++i) {
        const Vec3 p(u(rng), u(rng), u(rng) / 4);
        wrong += lazy->distance(p) != ref->distance(p);
      }
    });
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
}

// The grid's distance transform is built by the first query far from every
// obstacle, whichever thread asks: several threads asking far and near at
// once all get the k-d tree's answers.
TEST(GridObstacleMap, ConcurrentFarQueriesAgreeWhileTheGapsAreBuilt) {
  const std::vector<Vec3f> c = crate_centres(11);
  const ObstacleMapPtr kd = make_kdtree_obstacle_map(c, 0.25, 0.0);
  for (int round = 0; round < 5; ++round) {  // a fresh grid each round: its gaps not built yet
    const ObstacleMapPtr grid = make_grid_obstacle_map(c, 0.25, 0.0);
    std::atomic<int> wrong{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        std::mt19937 rng(200 + 10 * round + t);
        std::uniform_real_distribution<double> u(-25, 25), high(8, 40);
        for (int i = 0; i < 500; ++i) {
          // Far above the crates and the floor (a walk from there needs the
          // transform), or anywhere.
          const Vec3 p(u(rng), u(rng), i % 2 ? high(rng) : u(rng) / 4);
          wrong += std::abs(kd->distance(p) - grid->distance(p)) > 1e-6 * (1.0 + kd->distance(p));
        }
      });
    for (std::thread& th : threads) th.join();
    EXPECT_EQ(wrong.load(), 0) << "round " << round;
  }
}

}  // namespace
