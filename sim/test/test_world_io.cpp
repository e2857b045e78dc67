// World files: errors that name file and line, the paper's worlds, the generator.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <Eigen/Eigenvalues>

#include "kestrel/sim/world.hpp"
#include "kestrel/sim/world_generator.hpp"
#include "kestrel/sim/world_io.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

const std::string kWorlds = std::string(KESTREL_SOURCE_DIR) + "/configs/worlds/";

std::string error_of(const std::string& yaml) {
  try {
    parse_world_spec(yaml, "bad.yaml", ".");
  } catch (const WorldFileError& e) {
    return e.what();
  }
  return "";
}

constexpr double kBody = 0.5;

}  // namespace

TEST(WorldYaml, UnknownKeyNamesFileLineAndKey) {
  const std::string e = error_of("name: x\nobjects:\n  - box: {center: [0, 0, 1], size: [1, 1, 1], yaww: 0}\n");
  EXPECT_NE(e.find("bad.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("yaww"), std::string::npos) << e;
}

TEST(WorldYaml, DuplicateKeyNamesItsLine) {
  const std::string e = error_of("name: x\nobjects:\n  - cylinder:\n      base: [0, 0, 0]\n      radius: 1\n      radius: 2\n      height: 2\n");
  EXPECT_NE(e.find("bad.yaml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate key 'radius'"), std::string::npos) << e;
}

TEST(WorldYaml, WrongTypeNamesLine) {
  const std::string e = error_of("name: x\nobjects:\n  - cylinder:\n      base: [0, 0, 0]\n      radius: wide\n      height: 2\n");
  EXPECT_NE(e.find("bad.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("radius"), std::string::npos) << e;
}

TEST(WorldYaml, WrongVectorLengthAndNegativeSize) {
  EXPECT_NE(error_of("name: x\nstart: {position: [0, 0]}\n").find("bad.yaml:2:"), std::string::npos);
  EXPECT_NE(error_of("name: x\nobjects:\n  - box: {center: [0, 0, 1], size: [1, -1, 1]}\n").find("bad.yaml:3:"),
            std::string::npos);
}

TEST(WorldYaml, BadOpeningNamesTheWallsLine) {
  const std::string e = error_of(
      "name: x\nobjects:\n  - wall: {from: [0, 0], to: [4, 0], height: 3,\n           openings: [{offset: 3.5, width: 2, top: 2}]}\n");
  EXPECT_NE(e.find("bad.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("leaves the wall"), std::string::npos) << e;
}

TEST(WorldYaml, ActorTimesMustIncrease) {
  const std::string e = error_of(
      "name: x\nactors:\n  - name: p\n    waypoints:\n      - {t: 2, position: [0, 0, 0]}\n      - {t: 1, position: [1, 0, 0]}\n");
  EXPECT_NE(e.find("bad.yaml:6:"), std::string::npos) << e;
}

TEST(WorldYaml, SyntaxErrorAndMissingFile) {
  EXPECT_NE(error_of("name: x\nobjects: [\n").find("bad.yaml:"), std::string::npos);
  try {
    load_world_spec("/no/such/world.yaml");
    FAIL();
  } catch (const WorldFileError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/world.yaml"), std::string::npos);
  }
}

TEST(WorldYaml, MissingMeshNamesYamlLine) {
  const std::string e = error_of("name: x\nobjects:\n  - mesh: {file: nothere.stl}\n");
  EXPECT_NE(e.find("bad.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("nothere.stl"), std::string::npos) << e;
}

// Found by fuzzing (tests/fuzz/world): a map or list where a name belongs
// threw yaml-cpp's "bad conversion", naming neither file nor key.
TEST(WorldYaml, AMapWhereANameBelongsNamesFileAndLine) {
  EXPECT_EQ(error_of("name:  {kind: rooms, seed: 0.3}\n"), "bad.yaml:1: name must be a name, not a map");
  EXPECT_EQ(error_of("name: x\nobjects:\n  - [box]: {}\n"), "bad.yaml:3: an object's kind must be a name, not a list");
  EXPECT_EQ(error_of("name: x\ngenerate: {kind: [rooms]}\n"), "bad.yaml:2: generate.kind must be a name, not a list");
}

// Found by fuzzing (tests/fuzz/mesh): VTK allocated what a binary STL's
// triangle count claims (6.5 GB for 0x81818181) before reading any; the
// count is held against the file's size first.
TEST(WorldYaml, BinarySTLClaimingMoreTrianglesThanItHoldsIsRefused) {
  const std::string path = (std::filesystem::temp_directory_path() / "kestrel_huge_count.stl").string();
  std::string stl(80, '\x81');
  stl += std::string("\x81\x81\x81\x81", 4) + std::string(50, '\x81');
  std::ofstream(path, std::ios::binary) << stl;
  try {
    load_mesh(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "mesh file '" + path + "': binary STL declares 2172748161 triangles "
                                     "(108637408134 bytes), but the file has 134");
  }
  std::filesystem::remove(path);
}

// Found by fuzzing (tests/fuzz/mesh) when VTK read meshes: its PLY reader
// crashed on a header line it did not know (a null file), on an ASCII entry
// shorter than its properties (strtoul on a null word), on a misnamed face
// list and on faces naming vertices that do not exist. Kestrel's reader
// refuses each, naming the line.
TEST(WorldYaml, MalformedPLYMeshesAreRefusedNamingTheLine) {
  const std::string path = (std::filesystem::temp_directory_path() / "kestrel_bad_mesh.ply").string();
  auto error_for = [&](const std::string& ply) {
    std::ofstream(path) << ply;
    try {
      load_mesh(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string file = "mesh file '" + path + "': ";
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(error_for(head + "proent vertex 4\nend_header\n0 0 0\n1 0 0\n0 1 0\n"),
            file + "line 7: unknown header line 'proent' (ply, format, element, property, comment, obj_info, end_header)");
  EXPECT_EQ(error_for(head + "element face 1\nproperty list uchar uint vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"),
            file + "line 13: 'face' entry 0: the file ends before this entry's values");
  EXPECT_EQ(error_for(head + "element face 1\nproperty list uchar int vertex_indvertex_indexices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
            file + "line 7: the 'face' element has no 'vertex_indices' list");
  EXPECT_EQ(error_for(head + face + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
            file + "line 13: 'face' entry 0: a face names vertex 7 of 3");
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  binary += std::string(36, '\0') + "\x03" + std::string("\0\0\0\0\1\0\0\0\7\0\0\0", 12);
  EXPECT_EQ(error_for(binary), file + "'face' entry 0 (byte 218): a face names vertex 7 of 3");
  EXPECT_EQ(error_for(head + face + "0 0 0\n1 0 0\n0 1 " + std::string(3, '\0') + "0\n3 0 1 2\n"),
            file + "line 12: 'vertex' entry 2: expected a number, found '???0'");
  EXPECT_EQ(error_for("ply\nformat ascii 1.0\nelement vertRex 3\nproperty float x\nend_header\n0\n1\n2\n"),
            file + "the PLY header has no 'vertex' element");
  std::filesystem::remove(path);
}

// Found by fuzzing (tests/fuzz/world): a generated world's size of 2e46
// overflowed the terrain's grid size (undefined behaviour).
TEST(WorldYaml, AGeneratedWorldBeyondItsSizeLimitIsAnError) {
  const std::string e = error_of("name: r\ngenerate: {kind: rubble, seed: 3, size: [30, 2e46, 8], density: 0.5}\n");
  EXPECT_EQ(e, "bad.yaml:2: generate: generate_world: sizes must be at most 500 m long and wide, 100 m high");
}

// Found by fuzzing (tests/fuzz/mesh): VTK kept an OBJ face's vertex
// numbers unchecked and its triangle filter read points that do not exist;
// Kestrel's reader refuses them.
TEST(WorldYaml, OBJFaceNamingAMissingVertexIsRefused) {
  const std::string path = (std::filesystem::temp_directory_path() / "kestrel_bad_face.obj").string();
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 7\n";
  try {
    load_mesh(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "mesh file '" + path + "': line 5: a face names vertex 7 of 3");
  }
  std::filesystem::remove(path);
}

TEST(WorldYaml, RoundTripKeepsGeometry) {
  const WorldSpec a = load_world_spec(kWorlds + "indoor_gate.yaml");
  const WorldSpec b = parse_world_spec(to_yaml(a), "roundtrip", ".");
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  ASSERT_EQ(a.walls.size(), b.walls.size());
  ASSERT_EQ(a.actors.size(), b.actors.size());
  World wa(a), wb(b);
  for (double x = -10; x < 30; x += 3.7)
    EXPECT_NEAR(wa.distance(Vec3(x, 9, 1.5), 15.0), wb.distance(Vec3(x, 9, 1.5), 15.0), 1e-6);
}

class PaperWorld : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperWorld, LoadsAndStartIsCollisionFree) {
  const auto w = World::load(kWorlds + GetParam() + ".yaml");
  EXPECT_EQ(w->name(), GetParam());
  const Vec3 start = w->start().position + Vec3(0, 0, 0.3);  // landed on the gear
  EXPECT_GT(w->distance(start, 0.0, DistanceTo::NotGround), kBody + 0.5);
  EXPECT_TRUE(w->bounds().contains(start));
  EXPECT_GT(w->triangle_count(), 50u);
}

TEST_P(PaperWorld, NamedPosesAreFree) {
  const auto w = World::load(kWorlds + GetParam() + ".yaml");
  ASSERT_FALSE(w->spec().poses.empty());
  for (const auto& [name, pose] : w->spec().poses) {
    if (pose.position.z() < 0.5) continue;  // a landing spot
    EXPECT_GT(w->distance(pose.position, 0.0, DistanceTo::NotGround), kBody + 0.5) << name;
    EXPECT_TRUE(w->bounds().contains(pose.position)) << name;
  }
}

TEST_P(PaperWorld, StructureWithinLidarRangeInEveryDirection) {
  // Odometry needs returns all around: from 2 m above the start, a horizontal
  // ray every 30 deg hits something within 50 m, or at least 9 of the 12 do.
  const auto w = World::load(kWorlds + GetParam() + ".yaml");
  const Vec3 o = w->start().position + Vec3(0, 0, 2.0);
  int hits = 0;
  for (int k = 0; k < 12; ++k) {
    const double a = k * M_PI / 6;
    for (double el : {0.0, 0.05, -0.05})
      if (w->raycast(o, Vec3(std::cos(a) * std::cos(el), std::sin(a) * std::cos(el), std::sin(el)), 50.0, 0.0)) {
        ++hits;
        break;
      }
  }
  EXPECT_GE(hits, 9);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperWorld, ::testing::Values("control_test", "outdoor_passage", "indoor_gate"));

TEST(IndoorGate, HallAndGateHaveThePapersSize) {
  const auto w = World::load(kWorlds + "indoor_gate.yaml");
  // Through the gate at 2 m height the first 14 m are free (the person is not there yet).
  EXPECT_FALSE(w->raycast(Vec3(-5, 10, 2), Vec3::UnitX(), 14.0, 0.0));
  const auto left = w->raycast(Vec3(0, 10, 2), Vec3::UnitY(), 30.0, 0.0);
  ASSERT_TRUE(left);
  EXPECT_NEAR(left->range, 2.0, 1e-4);  // half of the 4 m gate
  const auto east = w->raycast(Vec3(12, 12.5, 6), Vec3::UnitX(), 40.0, 0.0);
  ASSERT_TRUE(east);
  EXPECT_NEAR(12 + east->range, 29.85, 1e-4);  // inner face of the east wall: a 30 m hall
  // 8 m to the roof's underside.
  const auto up = w->raycast(Vec3(12, 10, 1), Vec3::UnitZ(), 30.0, 0.0);
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->range, 7.0, 1e-4);
}

TEST(IndoorGate, PersonWalksIntoDoorwayAndLeaves) {
  const auto w = World::load(kWorlds + "indoor_gate.yaml");
  ASSERT_EQ(w->spec().actors.size(), 1u);
  const ActorSpec& p = w->spec().actors[0];
  EXPECT_DOUBLE_EQ(p.radius, 0.3);
  EXPECT_DOUBLE_EQ(p.height, 1.8);
  const double speed = (p.position_at(3.0) - p.position_at(2.0)).norm();
  EXPECT_NEAR(speed, 1.2, 0.01);
  const Vec3 doorway(0, 10, 1);
  EXPECT_GT(w->distance(doorway, 0.0, DistanceTo::NotGround), 1.5);   // not there at take-off
  EXPECT_LT(w->distance(doorway, 12.0, DistanceTo::NotGround), 0.01);  // standing in it
  EXPECT_GT(w->distance(doorway, 40.0, DistanceTo::NotGround), 1.5);  // gone again
}

TEST(OutdoorPassage, PassageIsAFewMetresWide) {
  const auto w = World::load(kWorlds + "outdoor_passage.yaml");
  const auto n = w->raycast(Vec3(15, 2, 5), Vec3::UnitY(), 20.0, 0.0);
  const auto s = w->raycast(Vec3(15, 2, 5), -Vec3::UnitY(), 20.0, 0.0);
  ASSERT_TRUE(n && s);
  EXPECT_GT(n->range + s->range, 3.0);
  EXPECT_LT(n->range + s->range, 5.0);
}

class Generated : public ::testing::TestWithParam<WorldKind> {};

TEST_P(Generated, SameSeedSameWorldAndFreeStart) {
  const WorldSpec a = generate_world(GetParam(), 42), b = generate_world(GetParam(), 42), c = generate_world(GetParam(), 43);
  EXPECT_EQ(to_yaml(a), to_yaml(b));
  EXPECT_NE(to_yaml(a), to_yaml(c));
  World w(a);
  EXPECT_GT(w.distance(a.start.position + Vec3(0, 0, 0.3), 0.0, DistanceTo::NotGround), kBody);
  EXPECT_GT(w.distance(a.poses.at("goal").position, 0.0, DistanceTo::NotGround), kBody);
  EXPECT_GT(a.boxes.size() + a.cylinders.size(), 5u);
}

TEST_P(Generated, FlightCeilingStaysUnderTheRoofAndAboveTheGoal) {
  const WorldSpec s = generate_world(GetParam(), 7);
  if (GetParam() == WorldKind::PillarForest) {
    EXPECT_FALSE(s.flight_ceiling) << "an open forest needs no ceiling";
    return;
  }
  ASSERT_TRUE(s.flight_ceiling);
  EXPECT_GT(*s.flight_ceiling, s.poses.at("goal").position.z() + 0.5);
  // Straight up from the goal the first thing hit is the roof, at least 1 m
  // above the ceiling (the body and the planner's clearance fit under it).
  const World w(s);
  const Vec3 above = s.poses.at("goal").position;
  const auto hit = w.raycast(above, Vec3::UnitZ(), 50.0, 0.0);
  ASSERT_TRUE(hit);
  EXPECT_GE(above.z() + hit->range, *s.flight_ceiling + 1.0 - 1e-4);  // ranges are floats
}

INSTANTIATE_TEST_SUITE_P(Kinds, Generated,
                         ::testing::Values(WorldKind::ClutteredHall, WorldKind::PillarForest, WorldKind::Rooms),
                         [](const ::testing::TestParamInfo<WorldKind>& i) {
                           return std::string(i.param == WorldKind::ClutteredHall  ? "ClutteredHall"
                                              : i.param == WorldKind::PillarForest ? "PillarForest"
                                                                                   : "Rooms");
                         });

TEST(Generator, RejectsBadParameters) {
  GeneratorParams p;
  p.density = 1.5;
  EXPECT_THROW(generate_world(WorldKind::PillarForest, 1, p), std::invalid_argument);
  p = {};
  p.length = -1;
  EXPECT_THROW(generate_world(WorldKind::Rooms, 1, p), std::invalid_argument);
}

TEST(WorldYaml, MeshIsResolvedRelativeToTheWorldFileAndPlaced) {
  const auto dir = std::filesystem::temp_directory_path() / "kestrel_sim_mesh_world";
  std::filesystem::create_directories(dir / "meshes");
  {
    std::ofstream obj(dir / "meshes" / "plate.obj");  // a 2 m x 2 m square in the x = 0 plane
    obj << "v 0 -1 -1\nv 0 1 -1\nv 0 1 1\nv 0 -1 1\nf 1 2 3 4\n";
    std::ofstream yaml(dir / "w.yaml");
    yaml << "name: meshy\nground: none\nobjects:\n  - mesh: {file: meshes/plate.obj, position: [6, 0, 2], yaw: 0.0, scale: 2}\n";
  }
  const auto w = World::load((dir / "w.yaml").string());
  ASSERT_EQ(w->spec().meshes.size(), 1u);
  EXPECT_EQ(w->spec().meshes[0].triangles.size(), 2u);  // the quad was split
  const auto hit = w->raycast(Vec3(0, 1.5, 3.5), Vec3::UnitX(), 20.0, 0.0);  // scaled to 4 m x 4 m
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range, 6.0, 1e-5);
  EXPECT_FALSE(w->raycast(Vec3(0, 2.5, 2), Vec3::UnitX(), 20.0, 0.0));
}

namespace {

/// Breadth-first search on a horizontal grid at height z: is there a path
/// along which a sphere of radius r clears the world?
bool reachable(const World& w, const Vec3& from, const Vec3& to, double z, double r, double cell = 0.2) {
  const Box& b = w.bounds();
  const int nx = int((b.max.x() - b.min.x()) / cell), ny = int((b.max.y() - b.min.y()) / cell);
  auto index = [&](const Vec3& p) {
    return std::make_pair(int((p.x() - b.min.x()) / cell), int((p.y() - b.min.y()) / cell));
  };
  auto centre = [&](int i, int j) { return Vec3(b.min.x() + (i + 0.5) * cell, b.min.y() + (j + 0.5) * cell, z); };
  std::vector<int8_t> state(size_t(nx) * ny, 0);  // 0 unknown, 1 free, -1 blocked, 2 visited
  auto free = [&](int i, int j) {
    int8_t& s = state[size_t(j) * nx + i];
    if (s == 0) s = w.distance(centre(i, j), 0.0, DistanceTo::NotGround) > r ? 1 : -1;
    return s == 1;
  };
  auto [si, sj] = index(from);
  auto [gi, gj] = index(to);
  std::vector<std::pair<int, int>> queue{{si, sj}};
  if (!free(si, sj)) return false;
  state[size_t(sj) * nx + si] = 2;
  for (size_t q = 0; q < queue.size(); ++q) {
    auto [i, j] = queue[q];
    if (std::abs(i - gi) <= 1 && std::abs(j - gj) <= 1) return true;
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k], c = j + dj[k];
      if (a < 0 || c < 0 || a >= nx || c >= ny || !free(a, c)) continue;
      state[size_t(c) * nx + a] = 2;
      queue.emplace_back(a, c);
    }
  }
  return false;
}

}  // namespace

TEST_P(Generated, GoalIsReachableFromTheStartForTheBody) {
  for (uint64_t seed : {1, 2, 3}) {
    const WorldSpec s = generate_world(GetParam(), seed);
    World w(s);
    EXPECT_TRUE(reachable(w, s.start.position, s.poses.at("goal").position, 1.2, kBody)) << "seed " << seed;
  }
}

// What the campaigns need: a way the paper's planner can take, which keeps
// d_min = 1 m from everything (doors, gaps between trunks). Not for the hall:
// the planner may climb over its crates and racks, so a horizontal search at
// one height says nothing there.
class NotOverflown : public ::testing::TestWithParam<WorldKind> {};

TEST_P(NotOverflown, GoalIsReachableKeepingThePlannersSafetyDistance) {
  constexpr double kDMin = 1.0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const WorldSpec s = generate_world(GetParam(), seed);
    World w(s);
    EXPECT_TRUE(reachable(w, s.start.position, s.poses.at("goal").position, 1.5, kDMin + 0.1)) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, NotOverflown, ::testing::Values(WorldKind::PillarForest, WorldKind::Rooms),
                         [](const ::testing::TestParamInfo<WorldKind>& i) {
                           return std::string(i.param == WorldKind::PillarForest ? "PillarForest" : "Rooms");
                         });

TEST(PaperWorlds, NamedPosesAreReachableFromTheStart) {
  struct Case {
    const char* world;
    const char* pose;
    double z;
  };
  for (const Case& c : {Case{"outdoor_passage", "target_1", 4.0}, Case{"outdoor_passage", "target_2", 3.0},
                        Case{"indoor_gate", "observation", 2.5}}) {
    const auto w = World::load(kWorlds + c.world + ".yaml");
    EXPECT_TRUE(reachable(*w, w->start().position, w->spec().poses.at(c.pose).position, c.z, kBody)) << c.world << " " << c.pose;
  }
}

namespace {

/// How well a LiDAR at `at` fixes the horizontal position: the smaller over
/// the larger eigenvalue of the point-to-plane information sum(n n^T) of the
/// vertical surfaces it sees (n their horizontal normals). 0 means that a
/// slide along some horizontal direction leaves every range the same.
double horizontal_observability(const World& w, const Vec3& at) {
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  for (int e = 0; e < 32; ++e) {
    const double el = (-45.0 + 90.0 * e / 31) * M_PI / 180;  // the 128-beam sensor's field, every fourth beam
    for (int a = 0; a < 360; ++a) {
      const double az = a * M_PI / 180;
      const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const auto hit = w.raycast(at, dir, 40.0, 0.0);
      if (!hit || std::abs(hit->normal.z()) > 0.5) continue;  // no return, or the ground / a roof
      const Eigen::Vector2d n = hit->normal.head<2>().normalized();
      info += n * n.transpose();
    }
  }
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(info).eigenvalues();
  return ev(1) > 0 ? ev(0) / ev(1) : 0.0;
}

}  // namespace

TEST(Generator, HallYardFixesTheTakeOffPosition) {
  // Without the yard's objects this is 0.025 to 0.055 (only the front wall
  // and the gate's edges); indoor_gate's yard, where MARS is never
  // degenerate, gives 0.21. Every campaign seed must be well clear of the bare
  // hall.
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    const WorldSpec s = generate_world(WorldKind::ClutteredHall, seed);
    EXPECT_GT(horizontal_observability(World(s), s.start.position + Vec3(0, 0, 1.0)), 0.1) << "seed " << seed;
  }
}
