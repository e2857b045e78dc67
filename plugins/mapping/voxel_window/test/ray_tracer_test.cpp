// The ray walks behind VoxelWindowMap: the AVX-512 walk (eight rays at once)
// must visit exactly the voxels the scalar walk visits, and both exactly the
// voxels of the reference dda_traverse.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "kestrel/mapping/dda.hpp"
#include "kestrel/mapping/huge_array.hpp"
#include "kestrel/mapping/local_grid.hpp"
#include "ray_tracer.hpp"

namespace {

using namespace kestrel;
using namespace kestrel::mapping;

struct Fixture {
  LocalGrid grid{Eigen::Vector3i(7, 7, 5)};  // 128 x 128 x 32 voxels
  HugeArray<uint8_t> stamps{grid.cell_count()};
  std::vector<uint32_t> slots = std::vector<uint32_t>(1 << 20);
  std::vector<uint8_t> before = std::vector<uint8_t>(1 << 20);

  Fixture() { grid.set_lo(VoxelKey(-64, -64, -16)); }
  RayGrid ray_grid() {
    return RayGrid{grid.lo().x(), grid.lo().y(), grid.lo().z(), 128u, 128u, 32u, grid.mask().x(), grid.mask().y(),
                   grid.mask().z(), 7 - LocalGrid::kBrickBits, 7 - LocalGrid::kBrickBits, grid.table(0),
                   grid.table(1), grid.table(2), stamps.data(), 1};
  }
  // The slots the walk reported, sorted; checks each was reported once.
  std::vector<uint32_t> reported(const FreshOut& end) {
    std::vector<uint32_t> v(slots.data(), end.slot);
    std::sort(v.begin(), v.end());
    EXPECT_EQ(std::adjacent_find(v.begin(), v.end()), v.end());
    return v;
  }
};

VoxelKey key_of(const Vec3& p) { return (p / 0.25).array().floor().cast<int>(); }

TEST(RayTracer, ScalarWalkVisitsTheReferenceDdaVoxelsInsideTheBox) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (int c = 0; c < 300; ++c) {
    Fixture f;
    const Vec3 origin(u(rng) * 0.1, u(rng) * 0.1, u(rng) * 0.02);
    const VoxelKey k = key_of(Vec3(u(rng), u(rng), u(rng) * 0.2));
    const Vec3 from = origin / 0.25;
    const VoxelKey o = key_of(origin);
    size_t visits = 0;
    const FreshOut end = trace_ray(f.ray_grid(), o, setup_ray(from, o, k), FreshOut{f.slots.data(), f.before.data()},
                                   &visits);
    std::vector<uint32_t> expected;
    dda_traverse(from, (k.cast<double>().array() + 0.5).matrix(), k, [&](int x, int y, int z, int) {
      if (!f.grid.contains(VoxelKey(x, y, z))) return false;
      expected.push_back(f.grid.slot(x, y, z));
      return true;
    });
    EXPECT_EQ(visits, expected.size());
    std::sort(expected.begin(), expected.end());
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    ASSERT_EQ(f.reported(end), expected) << "case " << c;
  }
}

TEST(RayTracer, VectorWalkVisitsExactlyTheScalarWalksVoxels) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this CPU";
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  for (int c = 0; c < 64; ++c) {
    // Rays of one origin in batches of 1..8, also leaving the box and sharing voxels.
    const Vec3 origin(u(rng) * 0.1, u(rng) * 0.1, u(rng) * 0.02);
    const Vec3 from = origin / 0.25;
    const VoxelKey o = key_of(origin);
    const int count = 1 + c % 8;
    std::vector<RaySetup> rays;
    for (int r = 0; r < count; ++r) rays.push_back(setup_ray(from, o, key_of(Vec3(u(rng), u(rng), u(rng) * 0.2))));
    Fixture scalar, vector;
    size_t scalar_visits = 0, vector_visits = 0;
    FreshOut s_end{scalar.slots.data(), scalar.before.data()};
    for (const RaySetup& r : rays) s_end = trace_ray(scalar.ray_grid(), o, r, s_end, &scalar_visits);
    const FreshOut v_end = trace_rays_avx512(vector.ray_grid(), o, rays.data(), count,
                                             FreshOut{vector.slots.data(), vector.before.data()}, &vector_visits);
    EXPECT_EQ(vector_visits, scalar_visits) << "case " << c;
    ASSERT_EQ(vector.reported(v_end), scalar.reported(s_end)) << "case " << c;
    // Every reported voxel is stamped with the current scan, and only those.
    for (size_t s = 0; s < vector.grid.cell_count(); ++s) ASSERT_EQ(vector.stamps[s], scalar.stamps[s]);
  }
}

TEST(RayTracer, PreviousStampsAreReportedOnce) {
  // A voxel stamped by an earlier scan is reported with that stamp, a voxel
  // already stamped by this scan not at all.
  Fixture f;
  const Vec3 origin(0.1, 0.1, 0.1);
  const VoxelKey o = key_of(origin);
  const VoxelKey k(8, 0, 0);
  f.stamps[f.grid.slot(2, 0, 0)] = 200;
  f.stamps[f.grid.slot(3, 0, 0)] = 1;  // the current scan (now8 = 1)
  size_t visits = 0;
  const FreshOut end =
      trace_ray(f.ray_grid(), o, setup_ray(origin / 0.25, o, k), FreshOut{f.slots.data(), f.before.data()}, &visits);
  EXPECT_EQ(visits, 8u);
  ASSERT_EQ(end.slot - f.slots.data(), 7);
  for (int i = 0; i < 7; ++i) {
    const uint32_t s = f.slots[i];
    EXPECT_NE(s, f.grid.slot(3, 0, 0));
    EXPECT_EQ(f.before[i], s == f.grid.slot(2, 0, 0) ? 200 : 0);
  }
}

}  // namespace
