// The broken-plugin tests: every contract violation gives its exact, clear
// error, and none of them crashes the process.
#include <gtest/gtest.h>

#include <thread>

#include "kestrel/testing/recording_context.hpp"
#include "kestrel/loader.hpp"
#include "kestrel/slots.hpp"
#include "test_util.hpp"

using namespace kestrel;

namespace {
std::string broken(const std::string& c) { return std::string(KESTREL_BROKEN_DIR) + "/" + c; }

std::string problem_of(const PluginRegistry& r) {
  EXPECT_EQ(r.problems().size(), 1u);
  return r.problems().empty() ? "" : r.problems().front().message;
}

// The shared test context (kestrel/testing/recording_context.hpp).
using NullContext = kestrel::testing::RecordingContext;
}  // namespace

TEST(Loader, WrongAbiVersionIsRejectedBeforeAnythingElse) {
  PluginRegistry r({broken("bad_abi")}, false);
  EXPECT_TRUE(r.plugins().empty());
  EXPECT_EQ(problem_of(r), "plugin ABI version 999 does not match this framework's ABI version " +
                               std::to_string(kAbiVersion) + "; rebuild the plugin against this Kestrel");
  EXPECT_NE(r.problems()[0].library.find("libkestrel_planning_bad_abi.so"), std::string::npos);
}

TEST(Loader, UnknownSlotIsRejectedWithSuggestion) {
  PluginRegistry r({broken("bad_slot")}, false);
  EXPECT_TRUE(r.plugins().empty());
  EXPECT_EQ(problem_of(r), "plugin 'bad_slot' declares unknown slot 'planing' (did you mean 'planning'?); the slots are "
                           "hardware, odometry, mapping, estimation, planning, tracking, control");
}

TEST(Loader, UnresolvedSymbolFailsAtLoadNamingPathAndSymbol) {
  PluginRegistry r({broken("unresolved")}, false);
  EXPECT_TRUE(r.plugins().empty());
  const std::string m = problem_of(r);
  EXPECT_EQ(m.rfind("cannot load: ", 0), 0u) << m;
  EXPECT_NE(m.find("libkestrel_planning_unresolved.so"), std::string::npos) << m;
  EXPECT_NE(m.find("undefined symbol: kestrel_test_symbol_nobody_defines"), std::string::npos) << m;
}

TEST(Loader, LibraryWithoutDescriptorIsNotAPlugin) {
  PluginRegistry r({broken("no_descriptor")}, false);
  EXPECT_EQ(problem_of(r), "not a Kestrel plugin: no exported symbol 'kestrel_plugin_descriptor' (did you forget "
                           "KESTREL_PLUGIN(...)?)");
}

TEST(Loader, ThrowingConstructorBecomesPluginError) {
  PluginRegistry r({broken("ctor_throws")}, false);
  ASSERT_EQ(r.plugins().size(), 1u);
  try {
    r.create<Planner>("planning", "ctor_throws");
    FAIL() << "no error";
  } catch (const PluginError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("the constructor of planning plugin 'ctor_throws' (", 0), 0u) << m;
    EXPECT_NE(m.find(") threw: constructor failed on purpose"), std::string::npos) << m;
  }
}

TEST(Loader, ThrowingConfigureIsReportedNotFatal) {
  PluginRegistry r({broken("configure_throws")}, false);
  auto p = r.create<Planner>("planning", "configure_throws");
  NullContext ctx;
  try {
    p->configure(Params(), ctx);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "configure failed on purpose");
  }
}

TEST(Loader, TwoLibrariesWithOnePluginNameAreAnError) {
  PluginRegistry r({broken("twin")}, false);
  EXPECT_EQ(r.plugins().size(), 2u);
  try {
    r.find("planning", "twin");
    FAIL();
  } catch (const PluginError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("two libraries provide the planning plugin 'twin': ", 0), 0u) << m;
    EXPECT_NE(m.find("libkestrel_planning_twin_a.so and "), std::string::npos) << m;
    EXPECT_NE(m.find("libkestrel_planning_twin_b.so; remove one of them"), std::string::npos) << m;
  }
}

TEST(Loader, ObjectOfTheWrongInterfaceIsRejected) {
  PluginRegistry r({broken("wrong_class")}, false);
  try {
    r.create<Planner>("planning", "wrong_class");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("declares slot 'planning' but its object does not implement that slot's "
                                         "interface"),
              std::string::npos)
        << e.what();
  }
}

TEST(Loader, NotFoundListsWhatWasFoundAndWhereItLooked) {
  PluginRegistry r({KESTREL_TEST_PLUGIN_DIR, broken("bad_abi")}, false);
  try {
    r.find("planning", "straight_lin");
    FAIL();
  } catch (const PluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no planning plugin named 'straight_lin'. Did you mean 'straight_line'?"), std::string::npos) << m;
    EXPECT_NE(m.find("planning plugins found: straight_line"), std::string::npos) << m;
    EXPECT_NE(m.find("searched: "), std::string::npos) << m;
    EXPECT_NE(m.find("tests/plugins"), std::string::npos) << m;
    EXPECT_NE(m.find("could not use"), std::string::npos) << m;  // the near miss and why
  }
}

TEST(Loader, NameOfAnotherSlotIsPointedOut) {
  PluginRegistry r({KESTREL_TEST_PLUGIN_DIR}, false);
  try {
    r.find("planning", "pd");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("('pd' exists, but as a control plugin.)"), std::string::npos) << e.what();
  }
}

TEST(Loader, KestrelPluginPathIsSearched) {
  ::setenv("KESTREL_PLUGIN_PATH", KESTREL_TEST_PLUGIN_DIR, 1);
  PluginRegistry r;
  ::unsetenv("KESTREL_PLUGIN_PATH");
  EXPECT_NO_THROW(r.find("control", "pd"));
}

TEST(Loader, LibraryStaysLoadedWhileAnObjectLives) {
  std::shared_ptr<Planner> planner;
  {
    PluginRegistry r({KESTREL_TEST_PLUGIN_DIR}, false);
    planner = r.create<Planner>("planning", "straight_line");
  }
  // The registry is gone; the object's code must still be mapped.
  NullContext ctx;
  ParamSchema s;
  s.add_double("v_max", 1, "", {}, {}, "").add_double("a_max", 1, "", {}, {}, "").add_double("fail_after", 1e9, "", {}, {}, "");
  planner->configure(Params::defaults(s), ctx);
  PlanRequest rq;
  rq.goal = Vec3(2, 0, 0);
  rq.map = make_empty_obstacle_map();
  const PlanResult res = planner->plan(rq);
  EXPECT_EQ(res.status, PlanStatus::ExactSolution);
  EXPECT_NEAR(res.trajectory.sample(1e9).p.x(), 2.0, 1e-9);
  planner.reset();  // unloads here, after the destructor ran
}

TEST(Loader, ConcurrentRegistriesDoNotRace) {
  std::vector<std::thread> th;
  std::atomic<int> found{0};
  for (int i = 0; i < 4; ++i)
    th.emplace_back([&] {
      for (int k = 0; k < 5; ++k) {
        PluginRegistry r({KESTREL_TEST_PLUGIN_DIR}, false);
        auto c = r.create<Controller>("control", "pd");
        if (c) ++found;
      }
    });
  for (auto& t : th) t.join();
  EXPECT_EQ(found.load(), 20);
}

TEST(Loader, SchemaIsReadableWithoutConstructing) {
  PluginRegistry r({KESTREL_TEST_PLUGIN_DIR}, false);
  const PluginInfo& info = r.find("planning", "straight_line");
  ASSERT_NE(info.schema, nullptr);
  EXPECT_NE(info.schema->find("v_max"), nullptr);
  EXPECT_EQ(info.version, "1.0.0");
}
