#include "dodge/plan/balance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/plan/overlap_trim.hpp"
#include "partition_support.hpp"

namespace dodge::plan {
namespace {

using testing_support::holdersOf;
using testing_support::keepsCoverageAndShape;
using testing_support::partitionOf;

long long sumOfSquares(const Partition& p) {
  long long sum = 0;
  for (const Subarea& s : p.subareas) sum += static_cast<long long>(s.cells.size() * s.cells.size());
  return sum;
}

// What balanceSubareas promises for `after`, balanced from `before`: coverage and shapes kept,
// every cell held as often as before (shared cells stay where they were), the longest route not
// longer, and no two neighbouring subareas two or more cells apart where the larger could give
// the smaller a cell directly.
testing::AssertionResult isBalanced(const map::CellGrid& grid, const std::vector<map::CellId>& starts, const Partition& before,
                                    const Partition& after) {
  if (auto kept = keepsCoverageAndShape(grid, starts, before, after); !kept) return kept;
  const std::vector<int> holders = holdersOf(grid, after);
  if (holders != holdersOf(grid, before)) return testing::AssertionFailure() << "a cell's holder count changed";
  if (computeMetrics(grid, after).max > computeMetrics(grid, before).max) return testing::AssertionFailure() << "longest route grew";
  if (sumOfSquares(after) > sumOfSquares(before)) return testing::AssertionFailure() << "sizes grew apart";
  const map::CellGraph graph(grid);
  for (std::size_t a = 0; a < after.subareas.size(); ++a) {
    const auto& cells = after.subareas[a].cells;
    for (const map::CellId c : cells) {
      if (c == starts[a] || holders[static_cast<std::size_t>(c)] != 1) continue;
      std::vector<map::CellId> without;
      std::copy_if(cells.begin(), cells.end(), std::back_inserter(without), [&](map::CellId x) { return x != c; });
      if (!graph.isConnected(without)) continue;
      for (std::size_t b = 0; b < after.subareas.size(); ++b) {
        const auto& to = after.subareas[b].cells;
        if (b == a || to.size() + 2 > cells.size()) continue;
        for (const map::CellId nb : graph.neighbours(c)) {
          if (nb != map::kNoCell && std::binary_search(to.begin(), to.end(), nb)) {
            return testing::AssertionFailure() << "robot " << a << " (" << cells.size() << " cells) could give cell " << c
                                               << " to robot " << b << " (" << to.size() << " cells)";
          }
        }
      }
    }
  }
  return testing::AssertionSuccess();
}

// Along a corridor the larger subarea hands its border cells over until both have five.
TEST(BalanceSubareas, MovesBorderCellsUntilTheSizesAreEven) {
  const map::CellGrid g = map::parseTextMap("..........\n", "corridor").grid;
  const std::vector<map::CellId> starts{0, 9};
  Partition p = partitionOf({{0, 1, 2, 3, 4, 5, 6, 7}, {8, 9}});
  const Partition before = p;
  EXPECT_EQ(balanceSubareas(g, starts, p), 3);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{0, 1, 2, 3, 4}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{5, 6, 7, 8, 9}));
  EXPECT_TRUE(isBalanced(g, starts, before, p));
}

// Sizes 5, 4, 3 in a row: no neighbour is two cells smaller, so the middle subarea passes a cell
// on while taking one, and the ends even out to 4, 4, 4.
TEST(BalanceSubareas, PassesACellAlongAChainOfSubareas) {
  const map::CellGrid g = map::parseTextMap("............\n", "corridor").grid;
  const std::vector<map::CellId> starts{0, 6, 11};
  Partition p = partitionOf({{0, 1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11}});
  EXPECT_EQ(balanceSubareas(g, starts, p), 2);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{0, 1, 2, 3}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{4, 5, 6, 7}));
  EXPECT_EQ(p.subareas[2].cells, (std::vector<map::CellId>{8, 9, 10, 11}));
}

// Robot 0's only border cell next to robot 1 is the one that links its start to the rest (a cut
// cell); in the corridor robot 2's border cell is its start. Neither moves.
TEST(BalanceSubareas, NeverMovesAStartOrACellItsSubareaNeeds) {
  const map::CellGrid g = map::parseTextMap(
      "#.#\n"
      "...\n", "tee").grid;
  const std::vector<map::CellId> starts{g.id({1, 0}), g.id({1, 2})};
  Partition p = partitionOf({{g.id({1, 0}), g.id({1, 1}), g.id({0, 1})}, {g.id({1, 2})}});
  const Partition before = p;
  EXPECT_EQ(balanceSubareas(g, starts, p), 0);
  EXPECT_EQ(p.subareas[0].cells, before.subareas[0].cells);

  const map::CellGrid corridor = map::parseTextMap("......\n", "corridor").grid;
  const std::vector<map::CellId> corridor_starts{4, 5};
  Partition q = partitionOf({{0, 1, 2, 3, 4}, {5}});
  EXPECT_EQ(balanceSubareas(corridor, corridor_starts, q), 0);
  EXPECT_EQ(q.subareas[1].cells, (std::vector<map::CellId>{5}));
}

// Robot 0 holds the top corridor from its start at the right end; robot 1 comes up the shaft and
// touches it only at (0, 3), a cut cell of robot 0, so no single cell can move (8 against 3).
// The piece that hangs off robot 0's rest there, (0, 0)-(0, 3), touches robot 1 and moves whole:
// 4 against 7, the best any connected split has (robot 1 must hold (0, 3) to reach the far end).
TEST(BalanceSubareas, MovesAPieceBeyondACutCellWhenNoSingleCellCan) {
  const map::CellGrid g = map::parseTextMap(
      ".......0\n"
      "###.####\n"
      "###.####\n"
      "###1####\n", "shaft").grid;
  const std::vector<map::CellId> starts{g.id({0, 7}), g.id({3, 3})};
  Partition p = partitionOf({{0, 1, 2, 3, 4, 5, 6, 7}, {g.id({1, 3}), g.id({2, 3}), g.id({3, 3})}});
  const Partition before = p;
  EXPECT_EQ(balanceSubareas(g, starts, p), 4);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{4, 5, 6, 7}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{0, 1, 2, 3, g.id({1, 3}), g.id({2, 3}), g.id({3, 3})}));
  EXPECT_TRUE(isBalanced(g, starts, before, p));
}

// Robot 1 holds the bottom row from its start at (2, 2): (2, 1) is the only cell next to another
// subarea and a cut cell, and the piece (2, 0)-(2, 1) would leave robot 2 with 4, no smaller
// than robot 1 is, so no step moves anything (2, 4, 2). The look-ahead hands the piece over all
// the same and goes on: robot 2 then passes (0, 1) to robot 0, and the largest has 3 cells, the
// rounding limit of 8 cells among 3.
TEST(BalanceSubareas, LooksAheadPastAHandOverThatIsNoBetterByItself) {
  const map::CellGrid g = map::parseTextMap(
      "#..#\n"
      "#..#\n"
      "....\n", "cup").grid;
  const auto id = [&](int r, int c) { return g.id({r, c}); };
  const std::vector<map::CellId> starts{id(1, 2), id(2, 2), id(1, 1)};
  Partition p = partitionOf({{id(0, 2), id(1, 2)}, {id(2, 0), id(2, 1), id(2, 2), id(2, 3)}, {id(0, 1), id(1, 1)}});
  const Partition before = p;
  balanceSubareas(g, starts, p);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{id(0, 1), id(0, 2), id(1, 2)}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{id(2, 2), id(2, 3)}));
  EXPECT_EQ(p.subareas[2].cells, (std::vector<map::CellId>{id(1, 1), id(2, 0), id(2, 1)}));
  EXPECT_TRUE(isBalanced(g, starts, before, p));
}

// A cell two subareas share stays in both: the balance moves only cells one subarea holds. Here
// the subareas meet only at the shared cell 4, and robot 0 cannot spare cell 3 without losing 4,
// so nothing moves although the sizes are 5 and 2.
TEST(BalanceSubareas, LeavesSharedCellsWhereTheyAre) {
  const map::CellGrid g = map::parseTextMap("......\n", "corridor").grid;
  const std::vector<map::CellId> starts{0, 5};
  Partition p = partitionOf({{0, 1, 2, 3, 4}, {4, 5}});
  EXPECT_EQ(balanceSubareas(g, starts, p), 0);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{0, 1, 2, 3, 4}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{4, 5}));
}

// Voronoi ignores balance and MFC overlaps: balancing their plans on seeded terrains keeps every
// promise, is the same on a second run, and shortens the longest Voronoi route.
TEST(BalanceSubareas, KeepsEveryPromiseOnSeededPlans) {
  for (const char* name : {"voronoi", "mfc"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const map::Terrain t = map::generateTerrain({20, 20, seed, 8});
      const Partition before = testing_support::makeBaseline(name)->plan({&t.grid, t.starts, seed});
      Partition after = before;
      const int moved = balanceSubareas(t.grid, t.starts, after);
      EXPECT_TRUE(isBalanced(t.grid, t.starts, before, after)) << name << " seed " << seed;
      Partition again = before;
      EXPECT_EQ(balanceSubareas(t.grid, t.starts, again), moved);
      for (std::size_t k = 0; k < after.subareas.size(); ++k) EXPECT_EQ(again.subareas[k].cells, after.subareas[k].cells);
      if (std::string(name) == "voronoi") {
        EXPECT_LT(computeMetrics(t.grid, after).max, computeMetrics(t.grid, before).max) << "seed " << seed;
      }
    }
  }
}

// The post-pass a planner runs: with the trim and the balance both on, the longest route and the
// overlap are never worse than the trim alone gives, and coverage and shapes are kept.
TEST(RunPostPass, TrimmedAndBalancedBeatsTrimmedAlone) {
  int overlap_left = 0;
  for (const char* name : {"mfc", "awstc"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const map::Terrain t = map::generateTerrain({20, 20, seed, 8});
      const Partition before = testing_support::makeBaseline(name)->plan({&t.grid, t.starts, seed});
      Partition trimmed = before;
      const PostPassResult alone = runPostPass(t.grid, t.starts, trimmed, PostPass{true, false});
      EXPECT_EQ(alone.moved, 0);
      Partition both = before;
      const PostPassResult result = runPostPass(t.grid, t.starts, both, PostPass{true, true});
      EXPECT_TRUE(keepsCoverageAndShape(t.grid, t.starts, before, both)) << name << " seed " << seed;
      const Metrics mt = computeMetrics(t.grid, trimmed);
      const Metrics mb = computeMetrics(t.grid, both);
      EXPECT_LE(mb.max, mt.max) << name << " seed " << seed;
      EXPECT_LE(mb.overlap_cells, mt.overlap_cells) << name << " seed " << seed;
      EXPECT_GT(result.moved, 0) << name << " seed " << seed;
      overlap_left += mb.overlap_cells;
    }
  }
  EXPECT_EQ(overlap_left, 0);
}

// Around a hub both subareas need, keeping the hub shared gives a shorter longest route (3 and 3
// cells) than any split (4 and 1): the post-pass keeps it.
TEST(RunPostPass, KeepsAHubSharedWhenThatGivesTheShorterLongestRoute) {
  testing_support::SharedHub hub;
  const Partition before = hub.partition;
  runPostPass(hub.grid, hub.starts, hub.partition, PostPass{true, true});
  EXPECT_EQ(hub.partition.subareas[0].cells, before.subareas[0].cells);
  EXPECT_EQ(hub.partition.subareas[1].cells, before.subareas[1].cells);
}

TEST(BalanceSubareas, RefusesMismatchedStartsAndCellsOffTheGrid) {
  const map::CellGrid g = map::parseTextMap("...\n", "corridor").grid;
  Partition p = partitionOf({{0, 1}, {2}});
  const std::vector<map::CellId> one{0};
  EXPECT_THROW(balanceSubareas(g, one, p), std::invalid_argument);
  Partition off = partitionOf({{0, 1}, {2, 7}});
  const std::vector<map::CellId> two{0, 2};
  EXPECT_THROW(balanceSubareas(g, two, off), std::invalid_argument);
}

}  // namespace
}  // namespace dodge::plan
