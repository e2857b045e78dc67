// The per-voxel bit history of the sliding window: aging drops exactly the
// measurements older than N scans, and the decision is the config's.
#include <gtest/gtest.h>

#include "kestrel/mapping/window_history.hpp"

namespace {

using kestrel::mapping::VoxelHistory;
using kestrel::mapping::WindowHistory;

TEST(WindowHistory, AgingShiftsAndForgetsAfterNScans) {
  const WindowHistory w(30, 1, 0.32);
  VoxelHistory h;
  h.hits = 0b1;    // hit in the scan that stored it
  h.seen = 0b101;  // and a miss two scans before
  VoxelHistory a = w.aged(h, 27);
  EXPECT_EQ(WindowHistory::hits(a), 1);
  EXPECT_EQ(WindowHistory::observations(a), 2);
  a = w.aged(h, 28);  // the miss is 30 scans old now
  EXPECT_EQ(WindowHistory::hits(a), 1);
  EXPECT_EQ(WindowHistory::observations(a), 1);
  a = w.aged(h, 30);  // and the hit too
  EXPECT_EQ(WindowHistory::observations(a), 0);
  EXPECT_EQ(WindowHistory::observations(w.aged(h, 200)), 0);
}

TEST(WindowHistory, ListedFlagSurvivesAgingAndIsNoObservation) {
  const WindowHistory w(5, 1, 0.5);
  VoxelHistory h;
  h.hits = 1;
  h.seen = 1 | WindowHistory::kListed;
  const VoxelHistory a = w.aged(h, 9);
  EXPECT_TRUE(WindowHistory::listed(a));
  EXPECT_EQ(WindowHistory::observations(a), 0);
}

TEST(WindowHistory, DecisionIsHitsAgainstRatioAndMinimum) {
  const WindowHistory w(30, 2, 0.32);
  VoxelHistory h;
  h.hits = 0b1;
  h.seen = 0b1;
  EXPECT_FALSE(w.occupied(h));  // 1 hit < min_hits
  h.hits = 0b11;
  h.seen = 0b111111;
  EXPECT_TRUE(w.occupied(h));  // 2 of 6 = 0.33 >= 0.32
  h.seen = 0b1111111;
  EXPECT_FALSE(w.occupied(h));  // 2 of 7 = 0.29
}

TEST(WindowHistory, StampAgeWrapsAt256) {
  EXPECT_EQ(WindowHistory::age(250, 260), 10u);
  EXPECT_EQ(WindowHistory::age(4, 4 + 256), 0u);
}

}  // namespace
