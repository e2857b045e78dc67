// The flight-mode table (flight_mode.hpp) against its specification here,
// written out again by hand (docs/architecture.md draws the same): every
// transition leads where it should, every other (mode, event) pair is
// refused and changes nothing.
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "flight_mode.hpp"

namespace kestrel {
namespace {

using M = FlightMode;
using E = FlightEvent;

constexpr M kModes[] = {M::Standby, M::Mission, M::Land, M::Hold, M::FailsafeLand, M::BlindDescent, M::MissionOver,
                        M::Disarmed, M::Pilot};
constexpr E kEvents[] = {E::Arm, E::LandTask, E::MissionTask, E::MissionEnd, E::Hold,
                         E::Resume, E::FailsafeLand, E::EstimateLost, E::Disarm, E::PilotTakeover};

struct Row {
  M from;
  E event;
  M to;
};

// The specification: what the flight loop did with its booleans before the table.
const std::vector<Row>& expected() {
  static const std::vector<Row> rows = {
      {M::Standby, E::Arm, M::Mission},
      {M::Standby, E::Hold, M::Hold},
      {M::Standby, E::FailsafeLand, M::FailsafeLand},
      {M::Mission, E::LandTask, M::Land},
      {M::Mission, E::MissionEnd, M::MissionOver},
      {M::Mission, E::Hold, M::Hold},
      {M::Mission, E::FailsafeLand, M::FailsafeLand},
      {M::Mission, E::EstimateLost, M::BlindDescent},
      {M::Land, E::MissionTask, M::Mission},
      {M::Land, E::MissionEnd, M::MissionOver},
      {M::Land, E::Hold, M::Hold},
      {M::Land, E::FailsafeLand, M::FailsafeLand},
      {M::Land, E::EstimateLost, M::BlindDescent},
      {M::Hold, E::Resume, M::Mission},
      {M::Hold, E::FailsafeLand, M::FailsafeLand},
      {M::Hold, E::EstimateLost, M::BlindDescent},
      {M::FailsafeLand, E::EstimateLost, M::BlindDescent},
      {M::FailsafeLand, E::Disarm, M::Disarmed},
      {M::BlindDescent, E::Disarm, M::Disarmed},
      {M::MissionOver, E::Hold, M::Hold},
      {M::MissionOver, E::FailsafeLand, M::FailsafeLand},
      {M::MissionOver, E::EstimateLost, M::BlindDescent},
      // The pilot (or the autopilot) takes the vehicle from every mode that flies it (issue 25).
      {M::Standby, E::PilotTakeover, M::Pilot},
      {M::Mission, E::PilotTakeover, M::Pilot},
      {M::Land, E::PilotTakeover, M::Pilot},
      {M::Hold, E::PilotTakeover, M::Pilot},
      {M::FailsafeLand, E::PilotTakeover, M::Pilot},
      {M::BlindDescent, E::PilotTakeover, M::Pilot},
      {M::MissionOver, E::PilotTakeover, M::Pilot},
  };
  return rows;
}

std::string name(const Row& r) {
  return std::string(to_string(r.from)) + " --" + to_string(r.event) + "--> " + to_string(r.to);
}

// A machine driven into `m` along the table's own transitions (breadth first from Standby).
FlightModeMachine machine_in(M m) {
  std::vector<std::vector<E>> path(std::size(kModes));
  std::vector<bool> seen(std::size(kModes), false);
  std::vector<M> queue = {M::Standby};
  seen[size_t(M::Standby)] = true;
  for (size_t i = 0; i < queue.size(); ++i)
    for (const FlightTransition& tr : kFlightTransitions)
      if (tr.from == queue[i] && !seen[size_t(tr.to)]) {
        seen[size_t(tr.to)] = true;
        path[size_t(tr.to)] = path[size_t(queue[i])];
        path[size_t(tr.to)].push_back(tr.event);
        queue.push_back(tr.to);
      }
  EXPECT_TRUE(seen[size_t(m)]) << to_string(m) << " cannot be reached from standby";
  FlightModeMachine fm;
  for (E e : path[size_t(m)]) EXPECT_NE(fm.apply(0.0, e, "to reach the mode"), nullptr);
  EXPECT_EQ(fm.mode(), m);
  return fm;
}

TEST(FlightMode, EveryTransitionOfTheSpecificationLeadsWhereItShould) {
  for (const Row& r : expected()) {
    SCOPED_TRACE(name(r));
    ASSERT_TRUE(next_mode(r.from, r.event).has_value());
    EXPECT_EQ(*next_mode(r.from, r.event), r.to);
    // And through the machine, with the change recorded as it happened.
    FlightModeMachine fm = machine_in(r.from);
    const size_t before = fm.changes().size();
    const FlightModeChange* c = fm.apply(12.5, r.event, "because");
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(fm.mode(), r.to);
    ASSERT_EQ(fm.changes().size(), before + 1);
    EXPECT_EQ(c->t, 12.5);
    EXPECT_EQ(c->from, r.from);
    EXPECT_EQ(c->event, r.event);
    EXPECT_EQ(c->to, r.to);
    EXPECT_EQ(c->cause, "because");
  }
}

TEST(FlightMode, EveryOtherEventIsRefusedAndChangesNothing) {
  std::set<std::pair<M, E>> allowed;
  for (const Row& r : expected()) allowed.insert({r.from, r.event});
  int refused = 0;
  for (M m : kModes)
    for (E e : kEvents) {
      if (allowed.count({m, e})) continue;
      SCOPED_TRACE(std::string(to_string(m)) + " on " + to_string(e));
      EXPECT_FALSE(next_mode(m, e).has_value());
      FlightModeMachine fm = machine_in(m);
      const size_t before = fm.changes().size();
      EXPECT_EQ(fm.apply(1.0, e, "refused"), nullptr);
      EXPECT_EQ(fm.mode(), m);
      EXPECT_EQ(fm.changes().size(), before);
      ++refused;
    }
  EXPECT_EQ(refused, int(std::size(kModes) * std::size(kEvents) - expected().size()));
}

TEST(FlightMode, TheTableHasExactlyTheSpecifiedRowsOnceEach) {
  std::set<std::tuple<M, E, M>> spec, table;
  for (const Row& r : expected()) spec.insert({r.from, r.event, r.to});
  std::set<std::pair<M, E>> keys;
  for (const FlightTransition& tr : kFlightTransitions) {
    table.insert({tr.from, tr.event, tr.to});
    EXPECT_TRUE(keys.insert({tr.from, tr.event}).second)
        << "two rows for " << to_string(tr.from) << " on " << to_string(tr.event);
  }
  EXPECT_EQ(table, spec);
  EXPECT_EQ(std::size(kFlightTransitions), expected().size());
}

TEST(FlightMode, DisarmedAndPilotAreTheOnlyModesWithoutAWayOutAndEveryModeIsReached) {
  for (M m : kModes) {
    bool out = false;
    for (E e : kEvents) out = out || next_mode(m, e).has_value();
    EXPECT_EQ(out, m != M::Disarmed && m != M::Pilot) << to_string(m);
    machine_in(m);  // reachable from standby
  }
  // Every failsafe ends disarmed: from each supervised mode the table leads there.
  for (M m : {M::Hold, M::FailsafeLand, M::BlindDescent}) {
    FlightModeMachine fm = machine_in(m);
    fm.apply(0, E::FailsafeLand, "");
    fm.apply(0, E::Disarm, "");
    EXPECT_EQ(fm.mode(), M::Disarmed) << "from " << to_string(m);
  }
}

TEST(FlightMode, NominalAndFailsafeLandingSplitTheModesAsTheSupervisorDoes) {
  // nominal: the supervisor's mode is nominal; failsafe_landing: it is land.
  const std::set<M> nominal_modes = {M::Standby, M::Mission, M::Land, M::MissionOver};
  const std::set<M> landing_modes = {M::FailsafeLand, M::BlindDescent};
  for (M m : kModes) {
    EXPECT_EQ(nominal(m), nominal_modes.count(m) == 1) << to_string(m);
    EXPECT_EQ(failsafe_landing(m), landing_modes.count(m) == 1) << to_string(m);
  }
}

TEST(FlightMode, EveryModeAndEventHasItsOwnName) {
  std::set<std::string> modes, events;
  for (M m : kModes) EXPECT_TRUE(modes.insert(to_string(m)).second) << to_string(m);
  for (E e : kEvents) EXPECT_TRUE(events.insert(to_string(e)).second) << to_string(e);
  EXPECT_EQ(modes.count("?"), 0u);
  EXPECT_EQ(events.count("?"), 0u);
}

}  // namespace
}  // namespace kestrel
