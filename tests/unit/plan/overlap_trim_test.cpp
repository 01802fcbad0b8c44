#include "dodge/plan/overlap_trim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/metrics.hpp"
#include "partition_support.hpp"

namespace dodge::plan {
namespace {

using testing_support::holdersOf;
using testing_support::keepsCoverageAndShape;
using testing_support::partitionOf;

// What trimOverlaps promises for `after`, trimmed from `before`: the same cells covered, each
// subarea still connected and holding its start, gaining only cells others held before, the
// longest route not longer, and no shared cell left that one of its holders could have dropped.
testing::AssertionResult isTrimmed(const map::CellGrid& grid, const std::vector<map::CellId>& starts, const Partition& before,
                                   const Partition& after, HandOver hand_over = HandOver::kKeepLongest) {
  const map::CellGraph graph(grid);
  const Metrics mb = computeMetrics(grid, before);
  const Metrics ma = computeMetrics(grid, after);
  if (ma.overlap_cells > mb.overlap_cells) return testing::AssertionFailure() << "overlap grew";
  if (auto kept = keepsCoverageAndShape(grid, starts, before, after); !kept) return kept;
  if (hand_over == HandOver::kKeepLongest && ma.max > mb.max) {
    return testing::AssertionFailure() << "longest route grew from " << mb.max << " to " << ma.max;
  }
  if (hand_over == HandOver::kAny && ma.overlap_cells != 0) return testing::AssertionFailure() << ma.overlap_cells << " overlap left";
  const std::vector<int> holders = holdersOf(grid, after);
  for (std::size_t k = 0; k < after.subareas.size(); ++k) {
    const auto& a = after.subareas[k].cells;
    const auto& b = before.subareas[k].cells;
    for (const map::CellId c : a) {
      if (std::binary_search(b.begin(), b.end(), c)) continue;
      const bool held = std::any_of(before.subareas.begin(), before.subareas.end(), [&](const Subarea& s) {
        return std::binary_search(s.cells.begin(), s.cells.end(), c);
      });
      if (!held) return testing::AssertionFailure() << "robot " << k << ": gained cell " << c << " nobody held";
    }
    for (const map::CellId c : a) {
      if (c == starts[k] || holders[static_cast<std::size_t>(c)] < 2) continue;
      std::vector<map::CellId> without;
      std::copy_if(a.begin(), a.end(), std::back_inserter(without), [&](map::CellId x) { return x != c; });
      if (graph.isConnected(without)) {
        return testing::AssertionFailure() << "robot " << k << ": shared cell " << c << " could have been dropped";
      }
    }
  }
  return testing::AssertionSuccess();
}

// Two robots claimed the middle of a corridor twice: each drops its far end of the overlap.
TEST(TrimOverlaps, SplitsADoubleClaimedStretchOfCorridor) {
  const map::CellGrid g = map::parseTextMap("......\n", "corridor").grid;
  const std::vector<map::CellId> starts{0, 5};
  Partition p = partitionOf({{0, 1, 2, 3}, {2, 3, 4, 5}});
  const Partition before = p;
  EXPECT_EQ(trimOverlaps(g, starts, p), 2);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{0, 1, 2}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{3, 4, 5}));
  EXPECT_TRUE(isTrimmed(g, starts, before, p));
}

// The largest subarea sheds first, but never its start: here the shared cell is robot 1's start,
// so robot 0 gives it up although it is the smaller one.
TEST(TrimOverlaps, AStartStaysWithItsRobot) {
  const map::CellGrid g = map::parseTextMap(".....\n", "corridor").grid;
  const std::vector<map::CellId> starts{0, 1};
  Partition p = partitionOf({{0, 1}, {1, 2, 3, 4}});
  EXPECT_EQ(trimOverlaps(g, starts, p), 1);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{0}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{1, 2, 3, 4}));
}

// Of two holders, the larger drops the cell, so the longest route gets shorter.
TEST(TrimOverlaps, TheLargerHolderDropsTheCell) {
  const map::CellGrid g = map::parseTextMap(
      "....\n"
      "....\n", "room").grid;
  const std::vector<map::CellId> starts{0, 3};
  // Robot 0: the left half and cell 2; robot 1: the right half. Cell 2 is a leaf for both.
  Partition p = partitionOf({{0, 1, 2, 4, 5}, {2, 3, 6, 7}});
  EXPECT_EQ(trimOverlaps(g, starts, p), 1);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{0, 1, 4, 5}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{2, 3, 6, 7}));
}

// Robot 0 runs along the corridor and over robot 1's cell (1, 1), which both need: robot 0 hands
// (1, 1) and the cell beyond it to robot 1, whose subarea stays connected through (1, 1).
TEST(TrimOverlaps, ACutCellAndWhatLiesBeyondGoToTheOtherHolder) {
  const map::CellGrid g = map::parseTextMap(
      "#.###\n"
      ".....\n"
      "#.###\n", "tee").grid;
  const std::vector<map::CellId> starts{g.id({1, 4}), g.id({0, 1})};
  Partition p = partitionOf({{g.id({1, 0}), g.id({1, 1}), g.id({1, 2}), g.id({1, 3}), g.id({1, 4})},
                             {g.id({0, 1}), g.id({1, 1}), g.id({2, 1})}});
  const Partition before = p;
  EXPECT_EQ(trimOverlaps(g, starts, p), 1);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{g.id({1, 2}), g.id({1, 3}), g.id({1, 4})}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{g.id({0, 1}), g.id({1, 0}), g.id({1, 1}), g.id({2, 1})}));
  EXPECT_TRUE(isTrimmed(g, starts, before, p));
}

// A cell both subareas need stays in both when handing it over would make the receiver larger
// than the largest subarea: coverage and the longest route come first.
TEST(TrimOverlaps, ACellEveryHolderNeedsStaysShared) {
  testing_support::SharedHub hub;
  const map::CellGrid& g = hub.grid;
  const std::vector<map::CellId>& starts = hub.starts;
  Partition& p = hub.partition;
  const Partition before = p;
  EXPECT_EQ(trimOverlaps(g, starts, p), 0);
  EXPECT_EQ(p.subareas[0].cells, before.subareas[0].cells);
  EXPECT_EQ(p.subareas[1].cells, before.subareas[1].cells);
  // Handing over whatever the receiver's size (before a balancing pass): robot 0, the larger by
  // index, gives the hub and the cell beyond it to robot 1, and nothing is shared.
  EXPECT_EQ(trimOverlaps(g, starts, p, HandOver::kAny), 1);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{g.id({1, 0})}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{g.id({0, 1}), g.id({1, 1}), g.id({1, 2}), g.id({2, 1})}));
  EXPECT_TRUE(isTrimmed(g, starts, before, p, HandOver::kAny));
}

// The tree-growing baselines overlap on seeded terrains; trimming their plans keeps every promise.
TEST(TrimOverlaps, KeepsEveryPromiseOnOverlappingPlans) {
  int dropped = 0;
  for (const char* name : {"mfc", "awstc"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const map::Terrain t = map::generateTerrain({20, 20, seed, 8});
      const Partition before = testing_support::makeBaseline(name)->plan({&t.grid, t.starts, seed});
      Partition after = before;
      const int n = trimOverlaps(t.grid, t.starts, after);
      dropped += n;
      EXPECT_TRUE(isTrimmed(t.grid, t.starts, before, after)) << name << " seed " << seed;
      // A cell held h times counts h (h - 1) / 2 pairs; each drop removes at least one.
      EXPECT_GE(computeMetrics(t.grid, before).overlap_cells - computeMetrics(t.grid, after).overlap_cells, n)
          << name << " seed " << seed;
      Partition any = before;
      trimOverlaps(t.grid, t.starts, any, HandOver::kAny);
      EXPECT_TRUE(isTrimmed(t.grid, t.starts, before, any, HandOver::kAny)) << name << " seed " << seed;
    }
  }
  EXPECT_GT(dropped, 0);
}

TEST(TrimOverlaps, RefusesMismatchedStarts) {
  const map::CellGrid g = map::parseTextMap("...\n", "corridor").grid;
  Partition p = partitionOf({{0, 1}, {1, 2}});
  const std::vector<map::CellId> one{0};
  EXPECT_THROW(trimOverlaps(g, one, p), std::invalid_argument);
}

}  // namespace
}  // namespace dodge::plan
