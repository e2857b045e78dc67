// The operator's messages, in the shapes Foxglove and Lichtblick publish them.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/telemetry/operator_input.hpp"

using namespace kestrel;
using namespace kestrel::telemetry;

TEST(OperatorInput, PoseInFrameBecomesAGoalWithItsYaw) {
  const auto c = parse_goal(R"({"timestamp":{"sec":0,"nsec":0},"frame_id":"map",
    "pose":{"position":{"x":3,"y":-2,"z":1.5},"orientation":{"x":0,"y":0,"z":0.7071068,"w":0.7071068}}})");
  ASSERT_EQ(c.kind, OperatorCommand::Goal);
  EXPECT_DOUBLE_EQ(c.position.x(), 3);
  EXPECT_DOUBLE_EQ(c.position.y(), -2);
  EXPECT_DOUBLE_EQ(c.position.z(), 1.5);
  EXPECT_NEAR(c.yaw, M_PI / 2, 1e-6);
  EXPECT_FALSE(c.keep_altitude);
}

TEST(OperatorInput, RosPoseStampedOnTheGroundPlaneKeepsAltitude) {
  const auto c = parse_goal(R"({"header":{"frame_id":"map"},"pose":{"position":{"x":1,"y":2,"z":0},
    "orientation":{"x":0,"y":0,"z":0,"w":1}}})");
  ASSERT_EQ(c.kind, OperatorCommand::Goal);
  EXPECT_TRUE(c.keep_altitude);
  EXPECT_NEAR(c.yaw, 0, 1e-12);
}

TEST(OperatorInput, PoseWithCovarianceAndPointAreRead) {
  EXPECT_DOUBLE_EQ(parse_goal(R"({"pose":{"pose":{"position":{"x":4,"y":0,"z":2}}}})").position.x(), 4);
  const auto p = parse_goal(R"({"header":{"frame_id":""},"point":{"x":1,"y":1,"z":2}})");
  ASSERT_EQ(p.kind, OperatorCommand::Goal);
  EXPECT_TRUE(std::isnan(p.yaw));  // no orientation: keep the heading
}

TEST(OperatorInput, NullCoordinateIsNotFiniteAndOtherFramesAreRefused) {
  // JSON.stringify(NaN) is null: the executive must see a non-finite goal.
  const auto c = parse_goal(R"({"frame_id":"map","pose":{"position":{"x":null,"y":0,"z":1}}})");
  ASSERT_EQ(c.kind, OperatorCommand::Goal);
  EXPECT_FALSE(c.position.allFinite());
  const auto f = parse_goal(R"({"frame_id":"base_link","pose":{"position":{"x":1,"y":0,"z":1}}})");
  EXPECT_EQ(f.kind, OperatorCommand::Invalid);
  EXPECT_NE(f.problem.find("base_link"), std::string::npos);
  EXPECT_EQ(parse_goal("not json").kind, OperatorCommand::Invalid);
  EXPECT_EQ(parse_goal(R"({"frame_id":"map"})").kind, OperatorCommand::Invalid);
}

TEST(OperatorInput, HoldAndLandCommands) {
  EXPECT_EQ(parse_command(R"({"command":"hold"})").kind, OperatorCommand::Hold);
  EXPECT_EQ(parse_command(R"({"data":"land"})").kind, OperatorCommand::Land);
  const auto c = parse_command(R"({"command":"flip"})");
  EXPECT_EQ(c.kind, OperatorCommand::Invalid);
  EXPECT_NE(c.problem.find("flip"), std::string::npos);
}
