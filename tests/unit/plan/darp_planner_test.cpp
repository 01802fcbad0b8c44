// DARP: the partition invariants, the balance the paper reports on outdoor terrains, small maps
// whose answer can be worked out by hand, and the checks on options and input.
#include "dodge/plan/darp_planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/metrics.hpp"

namespace dodge::plan {
namespace {

using testing::HasSubstr;

// Sorted, disjoint, free, covering every free cell, each subarea connected and holding its start.
testing::AssertionResult isValidPartition(const Problem& problem, const Partition& partition) {
  const map::CellGrid& g = *problem.grid;
  if (partition.subareas.size() != problem.starts.size()) {
    return testing::AssertionFailure() << partition.subareas.size() << " subareas for " << problem.starts.size()
                                       << " robots";
  }
  const map::CellGraph graph(g);
  std::vector<int> owner(static_cast<std::size_t>(g.size()), -1);
  for (std::size_t k = 0; k < partition.subareas.size(); ++k) {
    const auto& cells = partition.subareas[k].cells;
    if (!std::is_sorted(cells.begin(), cells.end())) return testing::AssertionFailure() << "robot " << k << ": cells not sorted";
    for (map::CellId c : cells) {
      if (c < 0 || c >= g.size() || g.blocked(c)) {
        return testing::AssertionFailure() << "robot " << k << ": cell " << c << " is off the grid or blocked";
      }
      int& o = owner[static_cast<std::size_t>(c)];
      if (o >= 0) return testing::AssertionFailure() << "cell " << c << " is held by robots " << o << " and " << k;
      o = static_cast<int>(k);
    }
    if (!std::binary_search(cells.begin(), cells.end(), problem.starts[k])) {
      return testing::AssertionFailure() << "robot " << k << ": subarea lacks its start " << problem.starts[k];
    }
    if (!graph.isConnected(cells)) return testing::AssertionFailure() << "robot " << k << ": subarea is not connected";
  }
  for (map::CellId c = 0; c < g.size(); ++c) {
    if (g.isFree(c) && owner[static_cast<std::size_t>(c)] < 0) {
      const map::Cell cell = g.cell(c);
      return testing::AssertionFailure() << "free cell (" << cell.row << ", " << cell.col << ") is in no subarea";
    }
  }
  return testing::AssertionSuccess();
}

std::vector<map::CellId> startsOf(const map::LoadedMap& m) {
  std::vector<map::CellId> starts;
  for (const auto& s : m.starts) starts.push_back(m.grid.id(s.cell));
  return starts;
}

std::vector<map::CellId> range(map::CellId first, map::CellId last) {
  std::vector<map::CellId> out;
  for (map::CellId c = first; c <= last; ++c) out.push_back(c);
  return out;
}

TEST(DarpPlanner, IsNamedDarp) { EXPECT_EQ(DarpPlanner().name(), "darp"); }

// Outdoor terrains of 49x49 cells, 10% obstacles, with 8, 14 and 20 robots, where the published
// DARP reaches ratios of 1.003, 1.006 and 1.007. The rounding limit here is ceil(F/m) / (F/m) =
// 1.0032, 1.0042 and 1.0088 (F = 2161), so at 14 and 20 robots only that limit passes 1.01.
TEST(DarpPlanner, BalancesOutdoorTerrainsToTheRoundingLimit) {
  const DarpPlanner planner;
  for (int robots : {8, 14, 20}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const map::Terrain t = map::generateTerrain({49, 49, seed, robots});
      const Problem problem{&t.grid, t.starts, seed};
      const DarpResult result = planner.solve(problem);
      ASSERT_TRUE(isValidPartition(problem, result.partition)) << robots << " robots, seed " << seed;
      const Metrics m = computeMetrics(t.grid, result.partition);
      EXPECT_TRUE(m.full_coverage);
      EXPECT_EQ(m.overlap_cells, 0);
      EXPECT_LE(m.ratio, 1.01) << robots << " robots, seed " << seed << ": threshold " << result.threshold_cells
                               << " after " << result.iterations << " iterations";
    }
  }
}

// Two 20x20 terrains (12 and 16 robots) where geodesic distances (this project's DARP before)
// stop above the rounding limit after a round of 20000 iterations, and Euclidean ones, as in the
// paper and the authors' implementations, reach it within 3000.
TEST(DarpPlanner, EuclideanDistancesReachTheRoundingLimitWhereGeodesicOnesStop) {
  DarpOptions geodesic = darpVariant("geodesic", "variant");
  geodesic.last_threshold = 1;  // round one only: the failure, without the relaxed rounds
  struct Case {
    std::uint64_t seed;
    int robots;
    double limit;  // ceil(F / m) / (F / m), F = 360
  };
  for (const Case c : {Case{8, 12, 1.0}, Case{10, 16, 23.0 / 22.5}}) {
    const map::Terrain t = map::generateTerrain({20, 20, c.seed, c.robots});
    const Problem problem{&t.grid, t.starts, c.seed};
    const DarpResult before = DarpPlanner(geodesic).solve(problem);
    ASSERT_TRUE(isValidPartition(problem, before.partition));
    EXPECT_GT(before.threshold_cells, 1) << "seed " << c.seed;
    EXPECT_EQ(before.iterations, 20000) << "seed " << c.seed;
    DarpOptions own;  // the default's iteration, without the balance pass that would end it sooner
    own.balance = false;
    const DarpResult now = DarpPlanner(own).solve(problem);
    ASSERT_TRUE(isValidPartition(problem, now.partition));
    EXPECT_EQ(now.threshold_cells, 1) << "seed " << c.seed;
    EXPECT_LT(now.iterations, 3000) << "seed " << c.seed;
    EXPECT_FALSE(now.geodesic_fallback);
    EXPECT_NEAR(computeMetrics(t.grid, now.partition).ratio, c.limit, 1e-9) << "seed " << c.seed;
  }
}

// The reference's schedule: termThr from 0 where (F - m) divides by m, rounds of 80000, 40000 and
// 20000 iterations, none after termThr = dcells = 2. No split of "01......" is both connected and
// within 2 cells, so it gives up there and the most balanced connected assignment is the answer.
TEST(DarpPlanner, ReferenceVariantGivesUpAfterItsLastThreshold) {
  const map::LoadedMap m = map::parseTextMap("01......\n", "corridor");
  const Problem problem{&m.grid, startsOf(m), 1};
  const DarpResult result = DarpPlanner(darpVariant("reference", "variant")).solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_EQ(result.partition.subareas[0].cells, range(0, 0));
  EXPECT_EQ(result.threshold_cells, 4);
  EXPECT_EQ(result.iterations, 80000 + 40000 + 20000);
}

// The default variant hands DARP's answer to the balance pass, and keeps what the iteration
// itself gave: one iteration on an open 4x4 leaves the nearest-start split (robot 0 gets less);
// the pass evens it to 8 and 8, each subarea connected. The reference and geodesic variants
// leave the answer as the iteration gives it.
TEST(DarpPlanner, TheDefaultBalancesWhatTheIterationLeftAndKeepsItsOwnNumbers) {
  const map::LoadedMap m = map::parseTextMap("01..\n....\n....\n....\n", "open");
  const Problem problem{&m.grid, startsOf(m), 1};
  DarpOptions o;
  o.total_iterations = 1;
  DarpOptions own_options = o;
  own_options.balance = false;
  const DarpResult own = DarpPlanner(own_options).solve(problem);
  const DarpResult balanced = DarpPlanner(o).solve(problem);
  ASSERT_TRUE(isValidPartition(problem, own.partition));
  ASSERT_TRUE(isValidPartition(problem, balanced.partition));
  const auto largest = [](const Partition& p) {
    return static_cast<int>(std::max(p.subareas[0].cells.size(), p.subareas[1].cells.size()));
  };
  EXPECT_GT(largest(own.partition), 8);
  EXPECT_EQ(own.own_largest, largest(own.partition));
  EXPECT_EQ(own.balance_moves, 0);
  EXPECT_EQ(balanced.partition.subareas[0].cells.size(), 8U);
  EXPECT_EQ(balanced.partition.subareas[1].cells.size(), 8U);
  EXPECT_EQ(balanced.own_largest, own.own_largest);
  EXPECT_EQ(balanced.balance_moves, own.own_largest - 8);
  EXPECT_EQ(balanced.threshold_cells, own.threshold_cells);  // the iteration's, not the pass's
  EXPECT_TRUE(DarpOptions{}.balance);
  EXPECT_FALSE(darpVariant("reference", "variant").balance);
  EXPECT_FALSE(darpVariant("geodesic", "variant").balance);
}

// Every balance_check iterations the default balances the best connected assignment met so far
// and ends once that is as balanced as the map allows: at ceil(F / m) on an open terrain, at the
// passage bound where that binds (robot 1 holds the corridor beyond its start: 7 cells). DARP's
// own iteration goes on for tens of thousands of iterations on both (cut at 20000 here).
TEST(DarpPlanner, TheDefaultEndsWhenItsBalancedAnswerIsAsGoodAsTheMapAllows) {
  DarpOptions own_options;
  own_options.balance = false;
  own_options.total_iterations = 20000;
  const map::Terrain t = map::generateTerrain({20, 20, 7, 16});
  const map::LoadedMap corridor = map::parseTextMap("01......\n", "corridor");
  struct Case {
    const map::CellGrid* grid;
    std::vector<map::CellId> starts;
    int best;  // the largest subarea no plan can beat
  };
  for (const Case& c : {Case{&t.grid, t.starts, 23}, Case{&corridor.grid, startsOf(corridor), 7}}) {
    const Problem problem{c.grid, c.starts, 7};
    const DarpResult own = DarpPlanner(own_options).solve(problem);
    const DarpResult balanced = DarpPlanner().solve(problem);
    ASSERT_TRUE(isValidPartition(problem, balanced.partition));
    EXPECT_TRUE(balanced.balance_ended);
    EXPECT_TRUE(balanced.balance_at_target);
    EXPECT_FALSE(own.balance_at_target);
    EXPECT_EQ(balanced.iterations % DarpOptions{}.balance_check, 0);
    EXPECT_LT(balanced.iterations, own.iterations);
    EXPECT_GE(balanced.balance_runs, 1);
    EXPECT_EQ(computeMetrics(*c.grid, balanced.partition).max, 4 * c.best);  // 4 route steps a cell
    EXPECT_GE(computeMetrics(*c.grid, own.partition).max, 4 * c.best);
  }
}

// 20x20 terrain 8 with 20 robots: no balanced result reaches ceil(F / m) = 18 cells (none is known
// to exist). The first connected assignment comes after 2,855 iterations and balances to 19 at
// the check of 3000; with a patience of 5000 the run ends at the check 5000 after that, not at
// the end of DARP's rounds.
TEST(DarpPlanner, TheDefaultEndsWhenItsLargestSubareaStopsFalling) {
  const map::Terrain t = map::generateTerrain({20, 20, 8, 20});
  const Problem problem{&t.grid, t.starts, 8};
  DarpOptions o;
  o.balance_patience = 5000;
  const DarpResult result = DarpPlanner(o).solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_TRUE(result.balance_ended);
  EXPECT_FALSE(result.balance_at_target);
  EXPECT_EQ(result.iterations, 8000);
  EXPECT_EQ(computeMetrics(t.grid, result.partition).max, 4 * 19);
}

// The depot floor of configs/maps at a 0.5 m tool width, its random starts of seed 2 (the robots'
// ids): with Euclidean distances no iteration has every region connected (walls between rooms
// that are near in a straight line). DARP's own spends its rounds so before it turns to the
// geodesic variant (cut at 60000 here: it goes on past 100000); the default turns after
// connect_patience iterations and gets a better balanced plan from far fewer.
TEST(DarpPlanner, WhereNoIterationConnectsTheDefaultTurnsGeodesicEarly) {
  const map::LoadedMap m = map::parseTextMap(
    "#############################\n"
    "###############.....#########\n"
    "###############.#...#########\n"
    "###############.#...#########\n"
    "#################.###########\n"
    "#.....0...#............2...##\n"
    "#.......75#...........#....##\n"
    "#.........#...#.......#....##\n"
    "#.........#######..##########\n"
    "#.........#######..##########\n"
    "#..............6.....4.....##\n"
    "#.1...3....................##\n"
    "#..........................##\n"
    "#############################\n",
      "depot");
  const Problem problem{&m.grid, startsOf(m), 1};
  DarpOptions own_options;
  own_options.balance = false;
  own_options.total_iterations = 60000;
  const DarpResult own = DarpPlanner(own_options).solve(problem);
  const DarpResult balanced = DarpPlanner().solve(problem);
  ASSERT_TRUE(isValidPartition(problem, own.partition));
  ASSERT_TRUE(isValidPartition(problem, balanced.partition));
  EXPECT_TRUE(own.geodesic_fallback);
  EXPECT_TRUE(balanced.geodesic_fallback);
  EXPECT_EQ(own.fallback_after, 60000);
  EXPECT_EQ(balanced.fallback_after, DarpOptions{}.connect_patience);
  const int own_max = computeMetrics(m.grid, own.partition).max;
  const int balanced_max = computeMetrics(m.grid, balanced.partition).max;
  EXPECT_LT(balanced_max, own_max);
  DarpOptions late;  // turning only after the budget, as DARP's own does, is no better balanced
  late.connect_patience = 60000;
  late.total_iterations = 60000;
  const DarpResult slow = DarpPlanner(late).solve(problem);
  EXPECT_TRUE(slow.geodesic_fallback);
  EXPECT_GE(computeMetrics(m.grid, slow.partition).max, balanced_max);
}

// Robot 0 is walled in at the corridor's end, so no round ever meets its goal: the budget over
// all rounds ends the run with the best connected assignment, and says so.
TEST(DarpPlanner, ABudgetOverAllRoundsEndsTheRunWithItsBestAssignment) {
  const map::LoadedMap m = map::parseTextMap("01......\n", "corridor");
  const Problem problem{&m.grid, startsOf(m), 1};
  DarpOptions o;
  o.total_iterations = 500;
  const DarpResult result = DarpPlanner(o).solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_TRUE(result.budget_spent);
  EXPECT_EQ(result.iterations, 500);
  EXPECT_EQ(result.iteration_budget, 500);
  EXPECT_EQ(result.threshold_cells, 4);  // 1 and 7 cells against a fair share of 4
  // Automatic: 6e9 / (F * m).
  const DarpResult automatic = DarpPlanner().solve(problem);
  EXPECT_EQ(automatic.iteration_budget, static_cast<int>(6e9 / (8.0 * 2)));
  EXPECT_FALSE(automatic.budget_spent);  // the rounds give up first: 20000 + 10000 + ... per threshold
  EXPECT_THROW(DarpPlanner(DarpOptions{.total_iterations = -1}), UsageError);
}

TEST(DarpPlanner, VariantNamesAreChecked) {
  const DarpOptions reference = darpVariant("reference", "variant");
  EXPECT_EQ(reference.start_distance, DarpDistance::kEuclidean);
  EXPECT_TRUE(reference.shrink_in_band);
  EXPECT_FALSE(reference.restart_rounds);
  EXPECT_TRUE(reference.reference_goal);
  EXPECT_EQ(reference.last_threshold, 2);
  const DarpOptions geodesic = darpVariant("geodesic", "variant");
  EXPECT_EQ(geodesic.start_distance, DarpDistance::kGeodesic);
  EXPECT_FALSE(geodesic.shrink_in_band);
  EXPECT_TRUE(geodesic.restart_rounds);
  try {
    (void)darpVariant("java", "--darp-variant");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--darp-variant: expected one of dodge, reference, geodesic, found 'java'"));
  }
}

TEST(DarpPlanner, SameSeedSamePartition) {
  const map::Terrain t = map::generateTerrain({30, 30, 5, 10});
  const Problem problem{&t.grid, t.starts, 5};
  const DarpPlanner planner;
  const DarpResult a = planner.solve(problem);
  const DarpResult b = planner.solve(problem);
  ASSERT_TRUE(isValidPartition(problem, a.partition));
  EXPECT_EQ(a.iterations, b.iterations);
  for (std::size_t k = 0; k < a.partition.subareas.size(); ++k) {
    EXPECT_EQ(a.partition.subareas[k].cells, b.partition.subareas[k].cells) << "robot " << k;
  }
}

// Eight cells in a row, a robot at each end: the only balanced connected split is down the middle.
TEST(DarpPlanner, SplitsACorridorBetweenItsEnds) {
  const map::LoadedMap m = map::parseTextMap("0......1\n", "corridor");
  const Problem problem{&m.grid, startsOf(m), 1};
  const DarpResult result = DarpPlanner().solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_EQ(result.partition.subareas[0].cells, range(0, 3));
  EXPECT_EQ(result.partition.subareas[1].cells, range(4, 7));
  EXPECT_EQ(result.threshold_cells, 1);
}

// Nine cells: f = 4.5, so one end gets 4 cells and the other 5 (the rounding limit).
TEST(DarpPlanner, GivesTheOddCellOfACorridorToOneSide) {
  const map::LoadedMap m = map::parseTextMap("0.......1\n", "corridor");
  const Problem problem{&m.grid, startsOf(m), 1};
  const Partition p = DarpPlanner().plan(problem);
  ASSERT_TRUE(isValidPartition(problem, p));
  const auto k0 = p.subareas[0].cells.size();
  EXPECT_TRUE(k0 == 4 || k0 == 5) << k0;
}

// Robot 1 stands between robot 0 and the rest of the corridor: robot 0 can hold nothing but its
// start, so no split within 1, 2 or 3 cells of f = 4 is connected; the threshold grows to 4 and the
// first connected split is the answer.
TEST(DarpPlanner, RelaxesTheThresholdWhenNoBalancedConnectedSplitExists) {
  const map::LoadedMap m = map::parseTextMap("01......\n", "corridor");
  const Problem problem{&m.grid, startsOf(m), 1};
  DarpOptions options;
  options.max_iterations = 64;
  const DarpResult result = DarpPlanner(options).solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_EQ(result.partition.subareas[0].cells, range(0, 0));
  EXPECT_EQ(result.partition.subareas[1].cells, range(1, 7));
  EXPECT_EQ(result.threshold_cells, 4);
  EXPECT_EQ(result.iterations, 64 + 32 + 16);  // t = 1, 2, 3 run out; t = 4 takes the first split
}

// Robot 0 keeps winning cells beyond robot 1's start and so is split almost every iteration: a
// stall limit ends each round long before its budget, with the same answer.
TEST(DarpPlanner, StallLimitEndsRoundsOfSplitRegionsEarly) {
  const map::LoadedMap m = map::parseTextMap("01......\n", "corridor");
  const Problem problem{&m.grid, startsOf(m), 1};
  DarpOptions options;
  options.max_iterations = 64;
  options.stall_iterations = 4;
  const DarpResult result = DarpPlanner(options).solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_EQ(result.partition.subareas[0].cells, range(0, 0));
  EXPECT_EQ(result.threshold_cells, 4);
  EXPECT_LT(result.iterations, 64 + 32 + 16);
}

TEST(DarpPlanner, SingleRobotGetsEveryFreeCell) {
  const map::LoadedMap m = map::parseTextMap(
      "0...#....\n"
      "....#....\n"
      "....#....\n"
      ".........\n",
      "walls");
  const Problem problem{&m.grid, startsOf(m), 1};
  const DarpResult result = DarpPlanner().solve(problem);
  ASSERT_TRUE(isValidPartition(problem, result.partition));
  EXPECT_EQ(static_cast<int>(result.partition.subareas[0].cells.size()), m.grid.freeCount());
  EXPECT_EQ(result.iterations, 1);
}

TEST(DarpPlanner, UnreachableFreeCellThrowsPlanningError) {
  const map::LoadedMap m = map::parseTextMap("0.#..\n", "pocket");
  const Problem problem{&m.grid, startsOf(m), 1};
  try {
    (void)DarpPlanner().plan(problem);
    FAIL() << "expected PlanningError";
  } catch (const PlanningError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cell (0, 3)"));
    EXPECT_THAT(e.what(), HasSubstr("reached"));
  }
}

TEST(DarpPlanner, RejectsOptionsOutOfRange) {
  const auto message = [](DarpOptions options) {
    try {
      const DarpPlanner planner(options);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DarpOptions o;
  o.max_iterations = -1;
  EXPECT_THAT(message(o), HasSubstr("max_iterations: expected 0 (automatic) or more, found -1"));
  o = {};
  o.last_threshold = -1;
  EXPECT_THAT(message(o), HasSubstr("last_threshold: expected 0 (none) or more, found -1"));
  o = {};
  o.stall_iterations = -1;
  EXPECT_THAT(message(o), HasSubstr("stall_iterations: expected 0 (off) or more, found -1"));
  o = {};
  o.connectivity_variation = 0.0;
  EXPECT_THAT(message(o), HasSubstr("connectivity_variation: expected a value in (0, 1)"));
  o = {};
  o.random_level = 1.0;
  EXPECT_THAT(message(o), HasSubstr("random_level: expected a value in [0, 1)"));
  o = {};
  o.random_level = std::nan("");
  EXPECT_THAT(message(o), HasSubstr("random_level"));
  o = {};
  o.balance_check = 0;
  EXPECT_THAT(message(o), HasSubstr("balance_check: expected 1 or more, found 0"));
  o = {};
  o.balance_patience = 0;
  EXPECT_THAT(message(o), HasSubstr("balance_patience: expected 1 or more, found 0"));
  o = {};
  o.connect_patience = 0;
  EXPECT_THAT(message(o), HasSubstr("connect_patience: expected 1 or more, found 0"));
  EXPECT_EQ(message(DarpOptions{}), "no error");
}

}  // namespace
}  // namespace dodge::plan
