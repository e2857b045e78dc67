// The generated worlds of meshes (issue 23, item 5): each is what it claims
// to be, measured through the ray caster: the tunnel degenerate along its
// axis, the crowns sparse, the rubble off-axis and rough, the smoke hall the
// cluttered hall in triangles; and the simulator rests the vehicle on
// terrain.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "kestrel/sim/simulator.hpp"
#include "kestrel/sim/world.hpp"
#include "kestrel/sim/world_generator.hpp"
#include "kestrel/sim/world_io.hpp"

namespace kestrel::sim {
namespace {

constexpr double kBody = 0.5;

GeneratorParams sized(double l, double w, double h, double density) {
  GeneratorParams p;
  p.length = l;
  p.width = w;
  p.height = h;
  p.density = density;
  return p;
}

/// The translation information of a point-to-plane alignment from `at`:
/// sum of n n^T over the hits of rays spread over the sphere.
Mat3 translation_information(const World& w, const Vec3& at, double max_range) {
  Mat3 info = Mat3::Zero();
  constexpr int kAz = 360, kEl = 64;
  for (int e = 0; e < kEl; ++e) {
    const double el = -0.78 + 1.56 * e / (kEl - 1);  // the OS0's +-45 deg
    for (int a = 0; a < kAz; ++a) {
      const double az = 2 * M_PI * a / kAz;
      const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const auto hit = w.raycast(at, d, max_range, 0.0, 0.3);
      if (hit) info += hit->normal * hit->normal.transpose();
    }
  }
  return info;
}

class MeshKinds : public ::testing::TestWithParam<WorldKind> {};

TEST_P(MeshKinds, DeterministicFreeAtStartAndGoalAndWrittenAsAReference) {
  const WorldSpec a = generate_world(GetParam(), 5), b = generate_world(GetParam(), 5), c = generate_world(GetParam(), 6);
  ASSERT_FALSE(a.meshes.empty());
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    ASSERT_EQ(a.meshes[i].vertices.size(), b.meshes[i].vertices.size());
    for (size_t k = 0; k < a.meshes[i].vertices.size(); ++k) ASSERT_EQ(a.meshes[i].vertices[k], b.meshes[i].vertices[k]);
  }
  EXPECT_FALSE(a.meshes.back().vertices == c.meshes.back().vertices) << "another seed, another world";
  const World w(a);
  // Resting on the gear at the start, and the goal, are clear of everything
  // but the ground.
  EXPECT_NEAR(w.ground_height(a.start.position.x(), a.start.position.y()), a.start.position.z(), 1e-4);
  EXPECT_GT(w.distance(a.start.position + Vec3(0, 0, 0.3), 0.0, DistanceTo::NotGround), kBody + 0.5);
  EXPECT_GT(w.distance(a.poses.at("goal").position, 0.0, DistanceTo::NotGround), kBody + 0.5);
  // The world file names the generator, and reading it makes the same world.
  const std::string yaml = to_yaml(a);
  EXPECT_NE(yaml.find("generate:"), std::string::npos) << yaml;
  EXPECT_LT(yaml.size(), 300u) << "a reference, not the triangles";
  const WorldSpec back = parse_world_spec(yaml, "generated.yaml", ".");
  ASSERT_EQ(back.meshes.size(), a.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) EXPECT_EQ(back.meshes[i].triangles.size(), a.meshes[i].triangles.size());
  EXPECT_EQ(back.poses.at("goal").position, a.poses.at("goal").position);
}

INSTANTIATE_TEST_SUITE_P(Kinds, MeshKinds,
                         ::testing::Values(WorldKind::Rubble, WorldKind::ForestYard, WorldKind::Tunnel, WorldKind::SmokeHall),
                         [](const ::testing::TestParamInfo<WorldKind>& i) { return name_of(i.param); });

TEST(Tunnel, DegenerateAlongItsAxisInsideButNotAtThePortal) {
  const World w(generate_world(WorldKind::Tunnel, 3, sized(120, 6, 5, 0.0)));
  auto ratio_along_axis = [&](const Vec3& at) {
    const Mat3 info = translation_information(w, at, 50.0);
    const double axis = Vec3::UnitX().dot(info * Vec3::UnitX());
    Eigen::SelfAdjointEigenSolver<Mat3> eig(info);
    return axis / eig.eigenvalues().maxCoeff();
  };
  const double middle = ratio_along_axis(Vec3(60, 0, 1.5)), portal = ratio_along_axis(Vec3(-3, 0, 1.5));
  std::printf("tunnel: axis information / largest: %.4f in the middle, %.4f before the portal\n", middle, portal);
  // MARS calls a direction degenerate below 0.02 of the largest eigenvalue.
  EXPECT_LT(middle, 0.02);
  EXPECT_GT(portal, 0.05);
  // Nothing within the LiDAR's range ahead or behind the middle.
  EXPECT_FALSE(w.raycast(Vec3(60, 0, 2), Vec3::UnitX(), 50.0, 0.0));
  EXPECT_FALSE(w.raycast(Vec3(60, 0, 2), -Vec3::UnitX(), 50.0, 0.0));
}

TEST(ForestYard, CrownsLetPartOfTheBeamsThrough) {
  const WorldSpec s = generate_world(WorldKind::ForestYard, 11, sized(40, 30, 8, 0.5));
  const World w(s);
  // Aim at crowns from 6 m away; count the beams that pass through.
  std::mt19937_64 rng(1);
  int aimed = 0, through = 0;
  const MeshSpec& trees = s.meshes[1];
  for (int k = 0; k < 400; ++k) {
    const Vec3 leaf = trees.vertices[std::uniform_int_distribution<size_t>(0, trees.vertices.size() - 1)(rng)];
    const Vec3 from = leaf + Vec3(-6, 0, 0);
    if (w.distance(from, 0.0, DistanceTo::NotGround) < 0.5) continue;
    const Vec3 d = (leaf - from).normalized();
    const auto hit = w.raycast(from, d, 12.0, 0.0);
    ++aimed;
    if (!hit || hit->range > 6.5) ++through;
  }
  const double share = double(through) / aimed;
  std::printf("forest_yard: %d of %d beams aimed at a leaf pass it (%.2f)\n", through, aimed, share);
  EXPECT_GT(aimed, 200);
  EXPECT_GT(share, 0.05) << "a crown is not a solid";
  EXPECT_LT(share, 0.9) << "a crown is not empty";
  // The ground is rough: heights spread by decimetres.
  double sum = 0, sum2 = 0;
  int n = 0;
  for (double x = 0; x < 40; x += 1.0)
    for (double y = 0; y < 30; y += 1.0, ++n) {
      const double z = w.ground_height(x, y);
      sum += z;
      sum2 += z * z;
    }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_GT(sd, 0.15);
}

TEST(Rubble, MostSurfacesAreNeitherLevelNorUpright) {
  const World w(generate_world(WorldKind::Rubble, 4, sized(30, 20, 8, 0.7)));
  int hits = 0, axis_aligned = 0;
  for (int a = 0; a < 720; ++a)
    for (int e = 0; e < 16; ++e) {
      const double az = 2 * M_PI * a / 720, el = -0.6 + 0.05 * e;
      const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const auto hit = w.raycast(Vec3(15, 10, 4), d, 50.0, 0.0);
      if (!hit || hit->kind == HitKind::Ground) continue;  // the rough ground is nearly level by nature
      ++hits;
      if (hit->normal.cwiseAbs().maxCoeff() > 0.999) ++axis_aligned;
    }
  std::printf("rubble: %d of %d hits on axis-aligned surfaces\n", axis_aligned, hits);
  EXPECT_GT(hits, 2000);
  EXPECT_LT(axis_aligned, hits / 4);  // a world of boxes: all of them
}

TEST(SmokeHall, IsTheClutteredHallInTrianglesWithSmoke) {
  const WorldSpec hall = generate_world(WorldKind::ClutteredHall, 9), smoky = generate_world(WorldKind::SmokeHall, 9);
  EXPECT_TRUE(smoky.boxes.empty() && smoky.walls.empty() && smoky.cylinders.empty());
  EXPECT_GE(smoky.smoke.size(), 4u);
  const World a(hall), b(smoky);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> x(-10, 35), y(-5, 25), z(0.2, 8);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(x(rng), y(rng), z(rng));
    // Outside the solids: inside one the boxes say 0, a mesh the way out.
    if (a.distance(p, 0, DistanceTo::NotGround) < 0.02) continue;
    worst = std::max(worst, std::abs(a.distance(p, 0, DistanceTo::NotGround) - b.distance(p, 0, DistanceTo::NotGround)));
  }
  // Pillars are 16-sided prisms: r (1 - cos(pi / 16)) <= 8 mm for r <= 0.4 m.
  EXPECT_LT(worst, 0.01);
}

TEST(Terrain, TheVehicleRestsOnItAndTouchingItIsACollision) {
  const WorldSpec s = generate_world(WorldKind::ForestYard, 2, sized(40, 30, 8, 0.4));
  SimConfig c;
  Simulator sim(std::make_shared<const World>(s), c);
  AttitudeCommand idle;
  idle.armed = false;
  sim.command(idle);
  sim.advance(2.0, nullptr, nullptr, nullptr, nullptr);
  const double ground = s.start.position.z();
  EXPECT_NEAR(sim.truth().pose.position.z(), ground + c.mav.gear_height, 1e-6);
  EXPECT_EQ(sim.collisions(), 0);
}

TEST(Terrain, GroundHeightFollowsTheTriangles) {
  const World w(generate_world(WorldKind::Rubble, 8));
  for (double x = -5; x < 30; x += 3.7)
    for (double y = 0; y < 20; y += 4.1) {
      const double h = w.ground_height(x, y);
      // Just above it the ground is at most a few centimetres away, just below it is inside.
      EXPECT_LT(w.distance(Vec3(x, y, h + 0.02), 0.0, DistanceTo::Terrain), 0.021) << x << " " << y;
      const auto down = w.raycast(Vec3(x, y, h + 0.5), -Vec3::UnitZ(), 5.0, 0.0);
      ASSERT_TRUE(down);
      EXPECT_LE(down->range, 0.5 + 1e-3);  // the terrain, or debris lying on it
    }
}

}  // namespace
}  // namespace kestrel::sim
