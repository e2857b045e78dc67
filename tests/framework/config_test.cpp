// A test per kind of config error: each names FILE:LINE:COL, all are reported
// at once, and a typo gets the closest valid key.
#include <gtest/gtest.h>

#include "kestrel/config.hpp"
#include "test_util.hpp"

using namespace kestrel;
using kestrel::test::TempDir;
using kestrel::test::testbed_pipeline;

namespace {
const PluginRegistry& registry() {
  static PluginRegistry r({KESTREL_TEST_PLUGIN_DIR}, false);
  return r;
}

std::vector<ConfigIssue> errors_of(const std::string& file) {
  try {
    load_pipeline(file, registry());
  } catch (const ConfigErrors& e) {
    return e.issues;
  }
  return {};
}

std::string all(const std::vector<ConfigIssue>& v) {
  std::string s;
  for (const auto& i : v) s += i.format() + "\n";
  return s;
}
const char* kMission = "    - {type: takeoff}\n    - {type: land}\n";
}  // namespace

TEST(Config, CleanPipelineValidates) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline(kMission));
  const PipelineConfig c = load_pipeline(f, registry());
  EXPECT_EQ(c.slots.at("planning").plugin, "straight_line");
  EXPECT_DOUBLE_EQ(c.slots.at("planning").latency, 0.1);
  EXPECT_EQ(c.mission.tasks.size(), 2u);
  EXPECT_DOUBLE_EQ(c.mission.tasks[0].params.get_double("altitude"), 1.5);  // default
  EXPECT_EQ(c.seed, 3u);
}

TEST(Config, MisspeltPluginParameterNamesFileLineAndSuggests) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline(kMission, "", "{}", "{}", "{v_maxx: 2}"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_EQ(e[0].loc.line, 8);
  EXPECT_EQ(e[0].format(), f + ":8:58: error: unknown key 'v_maxx' for planning plugin 'straight_line'; did you mean 'v_max'?");
}

TEST(Config, WrongTypeIsAnError) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline(kMission, "", "{}", "{}", "{v_max: fast}"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("'v_max': expected a number, got 'fast'"), std::string::npos) << e[0].message;
}

TEST(Config, OutOfRangeValueNamesTheRangeAndUnit) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline(kMission, "", "{}", "{}", "{v_max: 50}"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("value 50 is out of range [0.1, 10] m/s"), std::string::npos) << e[0].message;
}

TEST(Config, MissingRequiredValueIsAnError) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline("    - {type: goto, tolerance: 0.3}\n"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("mission task 'goto': missing required key 'position'"), std::string::npos) << e[0].message;
  EXPECT_EQ(e[0].loc.line, 15);
}

TEST(Config, VectorOfWrongLengthIsAnError) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline("    - {type: goto, position: [1, 2]}\n"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("expected 3 numbers, got 2"), std::string::npos);
}

TEST(Config, UnknownPluginNameListsTheFoundOnes) {
  TempDir d;
  std::string text = testbed_pipeline(kMission);
  text.replace(text.find("straight_line"), 13, "straight_lin");
  const auto f = d.write("p.yaml", text);
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("Did you mean 'straight_line'?"), std::string::npos) << e[0].message;
  EXPECT_NE(e[0].message.find("planning plugins found: straight_line"), std::string::npos);
  EXPECT_EQ(e[0].loc.line, 8);
}

TEST(Config, AllErrorsOfAFileAreReportedAtOnce) {
  TempDir d;
  std::string text = testbed_pipeline("    - {type: takof}\n", "rates: {controler: 50}\n", "{}", "{}", "{v_maxx: 2}",
                                      "{kp: -1}");
  const auto f = d.write("p.yaml", text);
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 4u) << all(e);
  EXPECT_NE(all(e).find("did you mean 'controller'?"), std::string::npos) << all(e);
  EXPECT_NE(all(e).find("unknown mission task type 'takof'; did you mean 'takeoff'?"), std::string::npos) << all(e);
  for (size_t i = 1; i < e.size(); ++i) EXPECT_LE(e[i - 1].loc.line, e[i].loc.line);  // in file order
}

TEST(Config, UnknownTopLevelKeyIsAnError) {
  TempDir d;
  const auto f = d.write("p.yaml", "misson: {}\n" + testbed_pipeline(kMission));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_EQ(e[0].format(), f + ":1:1: error: unknown top-level key 'misson'; did you mean 'mission'?");
}

TEST(Config, MissingSlotIsAnError) {
  TempDir d;
  std::string text = testbed_pipeline(kMission);
  text.erase(text.find("tracking:"), std::string("tracking: {plugin: follow}\n").size());
  const auto e = errors_of(d.write("p.yaml", text));
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("missing slot 'tracking'"), std::string::npos);
}

TEST(Config, EnumTypoSuggestsTheChoice) {
  TempDir d;
  const auto e = errors_of(d.write("p.yaml", testbed_pipeline(kMission, "timing: {charge: mesured}\n")));
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("'mesured' is not one of: fixed, measured; did you mean 'measured'?"), std::string::npos)
      << e[0].message;
}

TEST(Config, YamlSyntaxErrorNamesTheLine) {
  TempDir d;
  const auto f = d.write("p.yaml", "seed: 3\nrates: {scan: 10\nhardware: x\n");
  const auto e = errors_of(f);
  ASSERT_GE(e.size(), 1u);
  EXPECT_NE(e[0].message.find("YAML syntax error"), std::string::npos);
  EXPECT_GE(e[0].loc.line, 2);
}

TEST(Config, IncludeWithOverrideIsAFewLines) {
  TempDir d;
  d.write("base.yaml", testbed_pipeline(kMission));
  const auto f = d.write("variant.yaml", "include: base.yaml\nseed: 9\nplanning:\n  params: {v_max: 2.0}\n");
  const PipelineConfig c = load_pipeline(f, registry());
  EXPECT_EQ(c.seed, 9u);
  EXPECT_DOUBLE_EQ(c.slots.at("planning").params.get_double("v_max"), 2.0);
  EXPECT_DOUBLE_EQ(c.slots.at("planning").latency, 0.1);  // kept from the base
  EXPECT_EQ(c.mission.tasks.size(), 2u);
}

TEST(Config, ErrorInAnOverrideNamesTheOverridingFile) {
  TempDir d;
  d.write("base.yaml", testbed_pipeline(kMission));
  const auto f = d.write("variant.yaml", "include: base.yaml\nplanning:\n  params: {a_maxx: 2.0}\n");
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_EQ(e[0].loc.file, f);
  EXPECT_EQ(e[0].loc.line, 3);
}

TEST(Config, OverrideWithAnotherPluginReplacesTheParams) {
  TempDir d;
  d.write("base.yaml", testbed_pipeline(kMission, "", "{}", "{}", "{v_max: 2.0}"));
  // point_map has no v_max: merging the base's params would be an error.
  const auto f = d.write("variant.yaml", "include: base.yaml\nmapping: {plugin: point_map, params: {resolution: 0.25}}\n");
  EXPECT_NO_THROW(load_pipeline(f, registry()));
}

TEST(Config, IncludeCycleIsAnError) {
  TempDir d;
  d.write("a.yaml", "include: b.yaml\n");
  const auto f = d.write("b.yaml", "include: a.yaml\n");
  const auto e = errors_of(f);
  ASSERT_FALSE(e.empty());
  EXPECT_NE(all(e).find("include cycle"), std::string::npos) << all(e);
}

TEST(Config, MissingIncludeIsAnError) {
  TempDir d;
  const auto f = d.write("a.yaml", "include: nowhere.yaml\n");
  const auto e = errors_of(f);
  ASSERT_FALSE(e.empty());
  EXPECT_NE(all(e).find("cannot read config file"), std::string::npos);
  EXPECT_EQ(e[0].loc.line, 1);
}

// Found by fuzzing (tests/fuzz/config): an empty include names the
// including file's folder, which opened as a stream and then threw
// std::ios_base::failure out of the loader instead of a config error.
TEST(Config, IncludeOfAFolderIsAnError) {
  TempDir d;
  const auto f = d.write("a.yaml", "include: ['']\n");
  const auto e = errors_of(f);
  ASSERT_FALSE(e.empty());
  EXPECT_NE(all(e).find("is not a regular file (a directory: an empty include?)"), std::string::npos) << all(e);
  EXPECT_EQ(e[0].loc.line, 1);
}

TEST(Config, NonexistentWorldIsAnError) {
  TempDir d;
  const auto e = errors_of(d.write("p.yaml", "world: worlds/nope.yaml\n" + testbed_pipeline(kMission)));
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("does not exist"), std::string::npos);
}

TEST(Config, NonFiniteNumberIsRejected) {
  TempDir d;
  const auto e = errors_of(d.write("p.yaml", testbed_pipeline(kMission, "", "{}", "{}", "{v_max: .nan}")));
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_NE(e[0].message.find("finite"), std::string::npos) << e[0].message;
}

// issue 24: a key given twice was accepted, the first value used and the
// second silently dropped. Now each repeat is an error at its line, in a
// plugin's params and in a list's maps alike.
TEST(Config, DuplicateKeysAreErrorsAtTheirLines) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline("    - {type: takeoff, altitude: 2, altitude: 3}\n    - {type: land}\n",
                                                    "", "{}", "{}", "{v_max: 2, v_max: 3}"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 2u) << all(e);
  for (const auto& i : e) {
    EXPECT_NE(i.message.find("duplicate key"), std::string::npos) << i.format();
    EXPECT_EQ(i.loc.file, f);
  }
  EXPECT_EQ(e[0].loc.line, 8) << all(e);  // planning's params
  EXPECT_NE(e[0].message.find("'v_max' (first given at line 8)"), std::string::npos) << e[0].message;
  EXPECT_NE(e[1].message.find("'altitude'"), std::string::npos) << e[1].message;
}

// issue 24: a rate whose period is no multiple of timing.step was rounded
// silently (60 Hz on 5 ms ticks ran at 66.7 Hz). Now it is an error at its line.
TEST(Config, ARateTheStepDoesNotDivideIsAnError) {
  TempDir d;
  const auto f = d.write("p.yaml", testbed_pipeline(kMission, "rates: {controller: 60}\n"));
  const auto e = errors_of(f);
  ASSERT_EQ(e.size(), 1u) << all(e);
  EXPECT_EQ(e[0].loc.line, 11) << e[0].format();  // the rates line, after the slots
  EXPECT_NE(e[0].message.find("rates.controller: 60 Hz"), std::string::npos) << e[0].message;
  EXPECT_NE(e[0].message.find("66.6"), std::string::npos) << e[0].message;
  // 40 Hz is 5 ticks of 5 ms: fine.
  EXPECT_TRUE(errors_of(d.write("q.yaml", testbed_pipeline(kMission, "rates: {controller: 40}\n"))).empty());
}
