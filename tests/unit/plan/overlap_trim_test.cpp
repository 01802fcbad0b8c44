#include "dodge/plan/overlap_trim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/metrics.hpp"

namespace dodge::plan {
namespace {

// Subareas from cell lists in any order (a Partition's are sorted).
Partition partitionOf(std::vector<std::vector<map::CellId>> cells) {
  Partition p;
  for (auto& c : cells) {
    std::sort(c.begin(), c.end());
    p.subareas.push_back({std::move(c)});
  }
  return p;
}

// What trimOverlaps promises for `after`, trimmed from `before`: the same cells covered, each
// subarea still connected and holding its start, gaining only cells others held before, the
// longest route not longer, and no shared cell left that one of its holders could have dropped.
testing::AssertionResult isTrimmed(const map::CellGrid& grid, const std::vector<map::CellId>& starts, const Partition& before,
                                   const Partition& after) {
  const map::CellGraph graph(grid);
  const Metrics mb = computeMetrics(grid, before);
  const Metrics ma = computeMetrics(grid, after);
  if (ma.overlap_cells > mb.overlap_cells) return testing::AssertionFailure() << "overlap grew";
  std::vector<int> held_before(static_cast<std::size_t>(grid.size()), 0);
  std::vector<int> held_after(static_cast<std::size_t>(grid.size()), 0);
  for (std::size_t k = 0; k < before.subareas.size(); ++k) {
    for (const map::CellId c : before.subareas[k].cells) held_before[static_cast<std::size_t>(c)] = 1;
    for (const map::CellId c : after.subareas[k].cells) held_after[static_cast<std::size_t>(c)] = 1;
  }
  if (held_before != held_after) return testing::AssertionFailure() << "the covered cells changed";
  if (ma.max > mb.max) return testing::AssertionFailure() << "longest route grew from " << mb.max << " to " << ma.max;
  std::vector<int> holders(static_cast<std::size_t>(grid.size()), 0);
  for (const Subarea& s : after.subareas) {
    for (const map::CellId c : s.cells) ++holders[static_cast<std::size_t>(c)];
  }
  for (std::size_t k = 0; k < after.subareas.size(); ++k) {
    const auto& a = after.subareas[k].cells;
    const auto& b = before.subareas[k].cells;
    if (!std::is_sorted(a.begin(), a.end())) return testing::AssertionFailure() << "robot " << k << ": not sorted";
    for (const map::CellId c : a) {
      if (std::binary_search(b.begin(), b.end(), c)) continue;
      const bool held = std::any_of(before.subareas.begin(), before.subareas.end(), [&](const Subarea& s) {
        return std::binary_search(s.cells.begin(), s.cells.end(), c);
      });
      if (!held) return testing::AssertionFailure() << "robot " << k << ": gained cell " << c << " nobody held";
    }
    if (!std::binary_search(a.begin(), a.end(), starts[k])) return testing::AssertionFailure() << "robot " << k << ": lost its start";
    if (!graph.isConnected(a)) return testing::AssertionFailure() << "robot " << k << ": not connected";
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
  const map::CellGrid g = map::parseTextMap(
      "#.#\n"
      "...\n"
      "#.#\n", "cross").grid;
  const std::vector<map::CellId> starts{g.id({1, 0}), g.id({0, 1})};
  Partition p = partitionOf({{g.id({1, 0}), g.id({1, 1}), g.id({1, 2})}, {g.id({0, 1}), g.id({1, 1}), g.id({2, 1})}});
  const Partition before = p;
  EXPECT_EQ(trimOverlaps(g, starts, p), 0);
  EXPECT_EQ(p.subareas[0].cells, before.subareas[0].cells);
  EXPECT_EQ(p.subareas[1].cells, before.subareas[1].cells);
}

// The tree-growing baselines overlap on seeded terrains; trimming their plans keeps every promise.
TEST(TrimOverlaps, KeepsEveryPromiseOnOverlappingPlans) {
  int dropped = 0;
  for (const char* name : {"mfc", "awstc"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const map::Terrain t = map::generateTerrain({20, 20, seed, 8});
      const Partition before = makePlanner(name)->plan({&t.grid, t.starts, seed});
      Partition after = before;
      const int n = trimOverlaps(t.grid, t.starts, after);
      dropped += n;
      EXPECT_TRUE(isTrimmed(t.grid, t.starts, before, after)) << name << " seed " << seed;
      // A cell held h times counts h (h - 1) / 2 pairs; each drop removes at least one.
      EXPECT_GE(computeMetrics(t.grid, before).overlap_cells - computeMetrics(t.grid, after).overlap_cells, n)
          << name << " seed " << seed;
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
