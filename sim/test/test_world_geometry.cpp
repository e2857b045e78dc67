// Ray casting and distances against analytic values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "kestrel/sim/world.hpp"
#include "kestrel/sim/world_io.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

WorldSpec empty_spec() {
  WorldSpec s;
  s.name = "test";
  s.has_ground = false;
  return s;
}

double range_of(const World& w, const Vec3& o, const Vec3& d, double t = 0.0) {
  const auto hit = w.raycast(o, d.normalized(), 100.0, t);
  return hit ? hit->range : -1.0;
}

}  // namespace

TEST(RayBox, AxisAlignedFace) {
  WorldSpec s = empty_spec();
  s.boxes.push_back({Vec3(5, 0, 0), Vec3(2, 2, 2), 0.0});
  World w(s);
  const auto hit = w.raycast(Vec3::Zero(), Vec3::UnitX(), 100.0, 0.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 4.0, 1e-5);
  EXPECT_NEAR(hit->normal.x(), -1.0, 1e-6);
  EXPECT_EQ(hit->kind, HitKind::Static);
}

TEST(RayBox, YawedBoxHitsCorner) {
  WorldSpec s = empty_spec();
  s.boxes.push_back({Vec3(5, 0, 0), Vec3(2, 2, 2), M_PI / 4});
  World w(s);
  EXPECT_NEAR(range_of(w, Vec3::Zero(), Vec3::UnitX()), 5.0 - std::sqrt(2.0), 1e-5);
}

TEST(RayBox, ObliqueRayMatchesSlabIntersection) {
  WorldSpec s = empty_spec();
  s.boxes.push_back({Vec3(10, 3, 1), Vec3(4, 6, 2), 0.0});  // x in [8, 12]
  World w(s);
  const Vec3 d = Vec3(1, 0.2, 0.05).normalized();
  EXPECT_NEAR(range_of(w, Vec3::Zero(), d), 8.0 / d.x(), 1e-4);
}

TEST(RayBox, MissAboveAndBeyondMaxRange) {
  WorldSpec s = empty_spec();
  s.boxes.push_back({Vec3(5, 0, 0), Vec3(2, 2, 2), 0.0});
  World w(s);
  EXPECT_FALSE(w.raycast(Vec3(0, 0, 1.5), Vec3::UnitX(), 100.0, 0.0));
  EXPECT_FALSE(w.raycast(Vec3::Zero(), Vec3::UnitX(), 3.9, 0.0));
  EXPECT_TRUE(w.raycast(Vec3::Zero(), Vec3::UnitX(), 4.1, 0.0));
}

TEST(RayCylinder, SideHitCentreAndOffset) {
  WorldSpec s = empty_spec();
  s.cylinders.push_back({Vec3(6, 0, -1), 1.0, 2.0});
  World w(s);
  EXPECT_NEAR(range_of(w, Vec3::Zero(), Vec3::UnitX()), 5.0, 1e-5);
  // Offset chord: enters at x = 6 - sqrt(1 - 0.5^2).
  EXPECT_NEAR(range_of(w, Vec3(0, 0.5, 0), Vec3::UnitX()), 6.0 - std::sqrt(0.75), 1e-5);
  const auto hit = w.raycast(Vec3(0, 0.5, 0), Vec3::UnitX(), 100.0, 0.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->normal.y(), 0.5, 1e-5);  // radial normal at the entry point
}

TEST(RayCylinder, TopCapAndMissBesideIt) {
  WorldSpec s = empty_spec();
  s.cylinders.push_back({Vec3(6, 0, -1), 1.0, 2.0});
  World w(s);
  EXPECT_NEAR(range_of(w, Vec3(6, 0.3, 5), -Vec3::UnitZ()), 4.0, 1e-5);
  EXPECT_LT(range_of(w, Vec3(7.2, 0, 5), -Vec3::UnitZ()), 0.0);
}

TEST(RayGround, ObliqueRayAndUpwardMiss) {
  WorldSpec s = empty_spec();
  s.has_ground = true;
  s.ground_z = -1.0;
  World w(s);
  const auto hit = w.raycast(Vec3(0, 0, 1), Vec3(1, 0, -1).normalized(), 100.0, 0.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(hit->kind, HitKind::Ground);
  EXPECT_FALSE(w.raycast(Vec3(0, 0, 1), Vec3(1, 0, 0.1).normalized(), 100.0, 0.0));
}

TEST(RayWall, GateOpeningLetsRaysThrough) {
  WorldSpec s = empty_spec();
  WallSpec wall;
  wall.from = {5, -10};
  wall.to = {5, 10};
  wall.height = 8;
  wall.thickness = 0.3;
  wall.openings.push_back({10.0, 4.0, 0.0, 4.5});  // centred on y = 0
  s.walls.push_back(wall);
  World w(s);
  EXPECT_LT(range_of(w, Vec3(0, 0, 2), Vec3::UnitX()), 0.0);           // through the gate
  EXPECT_NEAR(range_of(w, Vec3(0, 0, 5), Vec3::UnitX()), 4.85, 1e-5);  // lintel above it
  EXPECT_NEAR(range_of(w, Vec3(0, 2.5, 2), Vec3::UnitX()), 4.85, 1e-5);  // beside it
}

TEST(RayActor, PersonIsWhereTheWaypointsSayAtThatTime) {
  WorldSpec s = empty_spec();
  ActorSpec a;
  a.name = "person";
  a.waypoints = {{0.0, Vec3(5, -6, -1)}, {10.0, Vec3(5, 6, -1)}};
  s.actors.push_back(a);
  World w(s);
  EXPECT_LT(range_of(w, Vec3::Zero(), Vec3::UnitX(), 0.0), 0.0);
  EXPECT_NEAR(range_of(w, Vec3::Zero(), Vec3::UnitX(), 5.0), 4.7, 1e-6);
  const auto hit = w.raycast(Vec3::Zero(), Vec3::UnitX(), 100.0, 5.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, HitKind::Actor);
  // Above its head (foot at -1, 1.8 m tall) there is nothing.
  EXPECT_LT(range_of(w, Vec3(0, 0, 1.0), Vec3::UnitX(), 5.0), 0.0);
}

TEST(RayCast, RejectsNonUnitDirectionAndBadRange) {
  World w(empty_spec());
  EXPECT_THROW(w.raycast(Vec3::Zero(), Vec3(2, 0, 0), 10.0, 0.0), std::invalid_argument);
  EXPECT_THROW(w.raycast(Vec3::Zero(), Vec3::UnitX(), -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(w.distance(Vec3(NAN, 0, 0), 0.0), std::invalid_argument);
}

TEST(Distance, BoxFaceEdgeInside) {
  WorldSpec s = empty_spec();
  s.boxes.push_back({Vec3(0, 0, 0), Vec3(2, 2, 2), 0.0});
  World w(s);
  EXPECT_NEAR(w.distance(Vec3(3, 0, 0), 0.0), 2.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(2, 2, 0), 0.0), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(w.distance(Vec3(2, 2, 2), 0.0), std::sqrt(3.0), 1e-12);
  EXPECT_EQ(w.distance(Vec3(0.5, 0, 0), 0.0), 0.0);
}

TEST(Distance, CylinderGroundAndActor) {
  WorldSpec s = empty_spec();
  s.has_ground = true;
  s.cylinders.push_back({Vec3(10, 0, 0), 0.5, 3.0});
  ActorSpec a;
  a.waypoints = {{0.0, Vec3(0, 10, 0)}, {10.0, Vec3(0, 0, 0)}};
  s.actors.push_back(a);
  World w(s);
  EXPECT_NEAR(w.distance(Vec3(10, 2.5, 1), 0.0, DistanceTo::NotGround), 2.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(10, 0, 5), 0.0, DistanceTo::NotGround), 2.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(5, 0, 1.5), 0.0), 1.5, 1e-12);  // the ground is nearest
  EXPECT_NEAR(w.distance(Vec3(2, 0, 1.0), 10.0, DistanceTo::NotGround), 1.7, 1e-12);  // actor arrived
}

namespace {

// A unit cube [4,5] x [-0.5,0.5] x [-0.5,0.5] in three file formats.
std::string write_cube(const std::string& ext) {
  const auto dir = std::filesystem::temp_directory_path() / "kestrel_sim_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / ("cube." + ext)).string();
  const double v[8][3] = {{4, -.5, -.5}, {5, -.5, -.5}, {5, .5, -.5}, {4, .5, -.5},
                          {4, -.5, .5},  {5, -.5, .5},  {5, .5, .5},  {4, .5, .5}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  std::ofstream out(path);
  if (ext == "obj") {
    for (auto& p : v) out << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (auto& t : f) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  } else if (ext == "ply") {
    out << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (auto& p : v) out << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (auto& t : f) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  } else {
    out << "solid cube\n";
    for (auto& t : f) {
      out << " facet normal 0 0 0\n  outer loop\n";
      for (int k = 0; k < 3; ++k) out << "   vertex " << v[t[k]][0] << " " << v[t[k]][1] << " " << v[t[k]][2] << "\n";
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid cube\n";
  }
  return path;
}

void check_cube_mesh(const std::string& ext) {
  WorldSpec s = empty_spec();
  s.meshes.push_back(load_mesh(write_cube(ext)));
  ASSERT_EQ(s.meshes.back().triangles.size(), 12u) << ext;
  World w(s);
  EXPECT_NEAR(range_of(w, Vec3::Zero(), Vec3::UnitX()), 4.0, 1e-5) << ext;
  EXPECT_NEAR(range_of(w, Vec3(4.5, 0, 3), -Vec3::UnitZ()), 2.5, 1e-5) << ext;
  EXPECT_NEAR(w.distance(Vec3(4.5, 0, 2), 0.0), 1.5, 1e-6) << ext;
  EXPECT_NEAR(w.distance(Vec3(6, 1.5, 0), 0.0), std::sqrt(2.0), 1e-6) << ext;
  // Searched within a bound: exact below it, the bound beyond it.
  EXPECT_NEAR(w.distance(Vec3(4.5, 0, 2), 0.0, DistanceTo::Everything, 2.0), 1.5, 1e-6) << ext;
  EXPECT_DOUBLE_EQ(w.distance(Vec3(4.5, 0, 2), 0.0, DistanceTo::Everything, 1.0), 1.0) << ext;
}

}  // namespace

TEST(RayMesh, ObjCubeRangesAndDistances) { check_cube_mesh("obj"); }
TEST(RayMesh, PlyCubeRangesAndDistances) { check_cube_mesh("ply"); }
TEST(RayMesh, StlCubeRangesAndDistances) { check_cube_mesh("stl"); }

TEST(RayMesh, MissingAndUnsupportedFilesAreNamed) {
  try {
    load_mesh("/nonexistent/thing.ply");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/thing.ply"), std::string::npos);
  }
  const std::string txt = (std::filesystem::temp_directory_path() / "kestrel_sim_mesh.txt").string();
  std::ofstream(txt) << "x";
  EXPECT_THROW(load_mesh(txt), std::invalid_argument);
}

TEST(RayFan, PacketsAgreeWithSingleRays) {
  WorldSpec s = empty_spec();
  s.has_ground = true;
  s.boxes.push_back({Vec3(5, 1, 1), Vec3(2, 3, 2), 0.3});
  s.cylinders.push_back({Vec3(-4, 2, 0), 0.7, 3.0});
  s.walls.push_back({{-8, -8}, {8, -8}, 0.0, 4.0, 0.2, {{8.0, 2.0, 0.0, 2.5}}});
  ActorSpec a;
  a.waypoints = {{0.0, Vec3(0, 5, 0)}};
  s.actors.push_back(a);
  World w(s);
  std::mt19937_64 rng(7);
  std::normal_distribution<float> n;
  std::vector<Vec3f> dirs(37);
  for (auto& d : dirs) d = Vec3f(n(rng), n(rng), n(rng)).normalized();
  std::vector<float> ranges(dirs.size()), cosi(dirs.size());
  const Vec3 o(0.1, -0.2, 1.5);
  w.raycast_fan(o, dirs.data(), int(dirs.size()), 0.3f, 50.f, 0.0, ranges.data(), cosi.data());
  int hits = 0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const auto hit = w.raycast(o, dirs[i].cast<double>().normalized(), 50.0, 0.0, 0.3);
    if (hit) {
      ++hits;
      EXPECT_NEAR(ranges[i], hit->range, 1e-3) << i;
      EXPECT_NEAR(cosi[i], std::abs(hit->normal.dot(dirs[i].cast<double>().normalized())), 1e-3) << i;
    } else {
      EXPECT_FALSE(std::isfinite(ranges[i])) << i;
    }
  }
  EXPECT_GT(hits, 10);
}

// A LiDAR column's fan lies in one plane: raycast_fan skips the actors whose
// bounding sphere is off it. Columns all round a person, some grazing them,
// must still see them exactly where single rays do.
TEST(RayFan, ColumnFansSeeAnActorAsSingleRaysDo) {
  WorldSpec s = empty_spec();
  s.has_ground = true;
  ActorSpec a;
  a.waypoints = {{0.0, Vec3(0.4, 5, 0)}};
  s.actors.push_back(a);
  World w(s);
  const Vec3 o(0.1, -0.2, 1.5);
  const Eigen::Matrix3f tilt = Eigen::AngleAxisf(0.1f, Vec3f::UnitX()).toRotationMatrix();  // a pitched vehicle
  int actor_hits = 0, grazing_columns = 0;
  for (int c = 0; c < 2048; ++c) {
    const float az = float(2 * M_PI * c / 2048);
    std::vector<Vec3f> dirs;
    for (int r = 0; r < 64; ++r) {
      const float el = float(-M_PI / 4 + (M_PI / 2) * r / 63);
      dirs.push_back(tilt * Vec3f(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)));
    }
    std::vector<float> ranges(dirs.size()), cosi(dirs.size());
    w.raycast_fan(o, dirs.data(), int(dirs.size()), 0.3f, 50.f, 0.0, ranges.data(), cosi.data());
    int hits_here = 0;
    for (size_t i = 0; i < dirs.size(); ++i) {
      const auto hit = w.raycast(o, dirs[i].cast<double>().normalized(), 50.0, 0.0, 0.3);
      ASSERT_EQ(bool(hit), std::isfinite(ranges[i])) << "column " << c << " ray " << i;
      if (!hit) continue;
      ASSERT_NEAR(ranges[i], hit->range, 1e-3) << "column " << c << " ray " << i;
      if (hit->range < 6.0 && dirs[i].z() > -0.2f) ++hits_here;  // on the person, not the ground
    }
    actor_hits += hits_here;
    grazing_columns += hits_here > 0 && hits_here < 20 ? 1 : 0;
  }
  EXPECT_GT(actor_hits, 200);
  EXPECT_GT(grazing_columns, 0);  // the person's edges were cast too
}

TEST(WallBoxes, OpeningsSplitTheWallAndBadOnesAreRejected) {
  WallSpec wall;
  wall.from = {0, 0};
  wall.to = {10, 0};
  wall.height = 4;
  wall.openings.push_back({5.0, 2.0, 0.5, 3.0});  // a window with sill and lintel
  const auto boxes = wall_boxes(wall);
  EXPECT_EQ(boxes.size(), 4u);
  double volume = 0;
  for (const auto& b : boxes) volume += b.size.prod();
  EXPECT_NEAR(volume, (10 * 4 - 2 * 2.5) * 0.2, 1e-9);
  wall.openings.push_back({5.5, 2.0, 0.0, 2.0});
  EXPECT_THROW(wall_boxes(wall), std::invalid_argument);  // overlap
  wall.openings = {{9.5, 2.0, 0.0, 2.0}};
  EXPECT_THROW(wall_boxes(wall), std::invalid_argument);  // leaves the wall
}

TEST(WorldBuild, BadElementsAreNamed) {
  WorldSpec s = empty_spec();
  s.boxes.push_back({Vec3(0, 0, 0), Vec3(1, 0, 1), 0.0});
  try {
    World w(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("box 0"), std::string::npos) << e.what();
  }
  s = empty_spec();
  ActorSpec a;
  a.name = "walker";
  a.waypoints = {{1.0, Vec3::Zero()}, {1.0, Vec3::UnitX()}};
  s.actors.push_back(a);
  try {
    World w(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("walker"), std::string::npos) << e.what();
  }
}
