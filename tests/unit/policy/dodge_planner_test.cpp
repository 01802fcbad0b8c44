#include "dodge/policy/dodge_planner.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/blocks.hpp"
#include "dodge/plan/metrics.hpp"
#include "untrained_policy.hpp"

namespace dodge::policy {
using plan::computeMetrics;
using plan::Metrics;
using plan::Partition;
using plan::Problem;
namespace {

// A policy file of freshly initialised weights: the planner's guarantees do not depend on
// training (full coverage, connected subareas holding their starts).
std::filesystem::path untrainedPolicy() {
  return testing_support::writeUntrainedPolicy(std::filesystem::temp_directory_path() /
                                               ("dodge-untrained-" + std::to_string(::getpid()) + ".policy"));
}

TEST(DodgePlanner, CoversEverythingWithConnectedSubareasHoldingStarts) {
  const auto path = untrainedPolicy();
  const DodgePlanner planner(DodgeOptions{path, false});
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const map::Terrain t = map::generateTerrain({8, 9, seed, 3});
    const Problem problem{&t.grid, t.starts, seed};
    const Partition p = planner.plan(problem);
    const Metrics m = computeMetrics(t.grid, p);
    EXPECT_TRUE(m.full_coverage) << "seed " << seed;
    const map::CellGraph graph(t.grid);
    for (std::size_t k = 0; k < p.subareas.size(); ++k) {
      EXPECT_TRUE(std::binary_search(p.subareas[k].cells.begin(), p.subareas[k].cells.end(), t.starts[k]));
      EXPECT_TRUE(graph.isConnected(p.subareas[k].cells)) << "robot " << k;
    }
    // Greedy decoding is deterministic.
    EXPECT_EQ(planner.plan(problem).subareas[0].cells, p.subareas[0].cells);
  }
  std::filesystem::remove(path);
}

// By default a cell the policy claimed twice is trimmed from all holders but one where it can be;
// keep_overlap gives the policy's subareas as chosen. Both cover everything.
TEST(DodgePlanner, TrimsDoubleClaimsUnlessAskedToKeepThem) {
  const auto path = untrainedPolicy();
  const DodgePlanner trimmed(DodgeOptions{path, false, {true, false}});
  const DodgePlanner kept(DodgeOptions{path, false, {false, false}});
  int kept_overlap = 0;
  int trimmed_overlap = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const map::Terrain t = map::generateTerrain({8, 9, seed, 3});
    const Problem problem{&t.grid, t.starts, seed};
    const Partition a = kept.plan(problem);
    const Partition b = trimmed.plan(problem);
    const Metrics ma = computeMetrics(t.grid, a);
    const Metrics mb = computeMetrics(t.grid, b);
    EXPECT_TRUE(mb.full_coverage) << "seed " << seed;
    EXPECT_LE(mb.max, ma.max) << "seed " << seed;
    const map::CellGraph graph(t.grid);
    for (std::size_t k = 0; k < b.subareas.size(); ++k) {
      EXPECT_TRUE(graph.isConnected(b.subareas[k].cells)) << "seed " << seed << " robot " << k;
    }
    kept_overlap += ma.overlap_cells;
    trimmed_overlap += mb.overlap_cells;
  }
  EXPECT_LT(trimmed_overlap, kept_overlap);  // untrained weights claim cells twice
  std::filesystem::remove(path);
}

// By default the subareas are balanced after the trim: the longest route is never longer than
// the trimmed plan's, and the untrained policy's uneven subareas get shorter longest routes.
TEST(DodgePlanner, BalancesTheSubareasUnlessAskedNotTo) {
  const auto path = untrainedPolicy();
  const DodgePlanner balanced(DodgeOptions{path, false});
  const DodgePlanner trimmed(DodgeOptions{path, false, {true, false}});
  int balanced_max = 0;
  int trimmed_max = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const map::Terrain t = map::generateTerrain({8, 9, seed, 3});
    const Problem problem{&t.grid, t.starts, seed};
    const Partition a = balanced.plan(problem);
    const Metrics ma = computeMetrics(t.grid, a);
    const Metrics mb = computeMetrics(t.grid, trimmed.plan(problem));
    EXPECT_TRUE(ma.full_coverage) << "seed " << seed;
    EXPECT_LE(ma.max, mb.max) << "seed " << seed;
    const map::CellGraph graph(t.grid);
    for (std::size_t k = 0; k < a.subareas.size(); ++k) {
      EXPECT_TRUE(graph.isConnected(a.subareas[k].cells)) << "seed " << seed << " robot " << k;
      EXPECT_TRUE(std::binary_search(a.subareas[k].cells.begin(), a.subareas[k].cells.end(), t.starts[k]));
    }
    balanced_max += ma.max;
    trimmed_max += mb.max;
  }
  EXPECT_LT(balanced_max, trimmed_max);
  std::filesystem::remove(path);
}

// --block 1 is the cell-level planner: the policy's episode on the grid itself, then the
// post-passes, exactly as before blocks existed.
TEST(DodgePlanner, BlockOneIsTheCellLevelPlanner) {
  const auto path = untrainedPolicy();
  DodgeOptions o{path, false};
  o.block = 1;
  const DodgePlanner planner(o);
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const map::Terrain t = map::generateTerrain({12, 11, seed, 4});
    const Problem problem{&t.grid, t.starts, seed};
    const LoadedPolicy& loaded = planner.policy();
    CoverageEnv env(t.grid, t.starts, {0, 1, 2, 3}, loaded.config.envConfig(false));
    EpisodeRunner<float> runner(loaded.config);
    Rng rng(seed);
    runner.play(loaded.params, env, Decoding::kGreedy, &rng, false);
    Partition expected = env.partition();
    plan::runPostPass(t.grid, t.starts, expected, {});
    const DodgePlanner::Detail d = planner.planDetail(problem);
    EXPECT_EQ(d.block, 1);
    ASSERT_EQ(d.partition.subareas.size(), expected.subareas.size());
    for (std::size_t k = 0; k < expected.subareas.size(); ++k) EXPECT_EQ(d.partition.subareas[k].cells, expected.subareas[k].cells);
  }
  std::filesystem::remove(path);
}

// The report up to the training horizon accounts for every turn of its N rounds, and the cells
// left uncovered after them are those its claims did not reach.
TEST(DodgePlanner, ReportsTheEpisodeUpToTheTrainingHorizon) {
  const auto path = untrainedPolicy();
  DodgeOptions o{path, false};
  o.block = 1;
  const DodgePlanner planner(o);
  int lazy = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const map::Terrain t = map::generateTerrain({10, 10, seed, 4});
    const DodgePlanner::HorizonReport h = planner.planDetail({&t.grid, t.starts, seed}).horizon;
    const int m = static_cast<int>(t.starts.size());
    EXPECT_EQ(h.horizon, (t.grid.freeCount() - m + m - 1) / m) << "seed " << seed;
    EXPECT_EQ(h.claims + h.lazy_enclosed + h.lazy_free, h.horizon * m) << "seed " << seed;
    EXPECT_EQ(h.uncovered, t.grid.freeCount() - m - (h.claims - h.overlap_claims)) << "seed " << seed;
    lazy += h.lazy_enclosed + h.lazy_free;
  }
  EXPECT_GT(lazy, 0);  // untrained weights choose lazy often: the counts are exercised
  std::filesystem::remove(path);
}

// Without the lazy node beside a free candidate no robot is lazy while it has one, and the
// untrained weights' lazy choices with one (there are some) turn into claims.
TEST(DodgePlanner, ClosingTheLazyNodeBesideAFreeCandidateLeavesOnlyEnclosedRobotsLazy) {
  const auto path = untrainedPolicy();
  DodgeOptions o{path, false};
  o.block = 1;
  const DodgePlanner open(o);
  o.lazy_with_free = false;
  const DodgePlanner closed(o);
  EXPECT_FALSE(closed.policy().config.lazy_with_free);
  int lazy_free_open = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const map::Terrain t = map::generateTerrain({10, 10, seed, 4});
    lazy_free_open += open.planDetail({&t.grid, t.starts, seed}).horizon.lazy_free;
    const DodgePlanner::HorizonReport h = closed.planDetail({&t.grid, t.starts, seed}).horizon;
    EXPECT_EQ(h.lazy_free, 0) << "seed " << seed;
  }
  EXPECT_GT(lazy_free_open, 0);
  std::filesystem::remove(path);
}

// gamma and f given at deployment replace the policy file's, and f reaches the episode: with f = 0
// no candidate has potential nodes, so each keeps its own score and the plans differ.
TEST(DodgePlanner, DeploymentSettingsReplaceThePolicyFiles) {
  const auto path = untrainedPolicy();
  DodgeOptions o{path, false, {false, false}};
  o.block = 1;
  const DodgePlanner as_saved(o);
  EXPECT_EQ(as_saved.policy().config.lookahead, 2);
  o.gamma = 0.5;
  o.lookahead = 0;
  const DodgePlanner unguided(o);
  EXPECT_DOUBLE_EQ(unguided.policy().config.gamma, 0.5);
  EXPECT_EQ(unguided.policy().config.lookahead, 0);
  o.lookahead = 6;
  const DodgePlanner far(o);
  EXPECT_EQ(far.policy().config.lookahead, 6);
  // f from the map: on 10x10, 10 / 2 = 5; a fixed f given as well wins.
  o.lookahead.reset();
  o.lookahead_side = 2;
  EXPECT_EQ(DodgePlanner(o).policy().config.lookahead_side, 2);
  o.lookahead = 4;
  EXPECT_EQ(DodgePlanner(o).policy().config.lookahead_side, 0);
  // Subareas that differ between two planners over three terrains.
  const auto differing = [](const DodgePlanner& x, const DodgePlanner& y) {
    int differ = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const map::Terrain t = map::generateTerrain({10, 10, seed, 4});
      const Problem problem{&t.grid, t.starts, seed};
      const Partition a = x.plan(problem);
      const Partition b = y.plan(problem);
      for (std::size_t k = 0; k < a.subareas.size(); ++k) differ += a.subareas[k].cells != b.subareas[k].cells ? 1 : 0;
    }
    return differ;
  };
  EXPECT_GT(differing(unguided, far), 0);
  // The turn order too: the same weights and f, another order, other plans.
  o.lookahead = 6;
  EXPECT_EQ(far.policy().config.turn_order, TurnOrder::kIds);
  o.turn_order = TurnOrder::kFewestFreeFirst;
  const DodgePlanner hemmed_in_first(o);
  EXPECT_EQ(hemmed_in_first.policy().config.turn_order, TurnOrder::kFewestFreeFirst);
  EXPECT_GT(differing(far, hemmed_in_first), 0);
  std::filesystem::remove(path);
}

// On blocks the plan still covers everything with connected subareas holding their starts, also
// where two robots start in one block; the policy's episode ran on the coarse grid.
TEST(DodgePlanner, BlocksCoverEverythingWithConnectedSubareas) {
  const auto path = untrainedPolicy();
  int shared = 0;
  for (const int b : {2, 3}) {
    DodgeOptions o{path, false};
    o.block = b;
    const DodgePlanner planner(o);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const map::Terrain t = map::generateTerrain({18, 17, seed, 6, 0.2});
      const DodgePlanner::Detail d = planner.planDetail({&t.grid, t.starts, seed});
      EXPECT_EQ(d.block, b);
      const plan::BlockGrid blocks(t.grid, b);
      std::vector<map::CellId> coarse_starts = blocks.blocksOf(t.starts);
      for (std::size_t k = 0; k < t.starts.size(); ++k) {
        EXPECT_TRUE(std::binary_search(d.coarse.subareas[k].cells.begin(), d.coarse.subareas[k].cells.end(), coarse_starts[k]));
      }
      std::sort(coarse_starts.begin(), coarse_starts.end());
      shared += static_cast<int>(std::adjacent_find(coarse_starts.begin(), coarse_starts.end()) != coarse_starts.end());
      const map::CellGraph graph(t.grid);
      for (const Partition* p : {&d.chosen, &d.partition}) {
        EXPECT_TRUE(computeMetrics(t.grid, *p).full_coverage) << "block " << b << " seed " << seed;
        for (std::size_t k = 0; k < p->subareas.size(); ++k) {
          EXPECT_TRUE(std::binary_search(p->subareas[k].cells.begin(), p->subareas[k].cells.end(), t.starts[k]));
          EXPECT_TRUE(graph.isConnected(p->subareas[k].cells)) << "block " << b << " seed " << seed << " robot " << k;
        }
      }
      EXPECT_LE(computeMetrics(t.grid, d.partition).overlap_cells, computeMetrics(t.grid, d.chosen).overlap_cells);
    }
  }
  EXPECT_GT(shared, 0);  // some terrain has two robots in one block
  std::filesystem::remove(path);
}

TEST(DodgePlanner, BlockSizesAreChecked) {
  EXPECT_EQ(parseBlockSize("auto", "block"), 0);
  EXPECT_EQ(parseBlockSize("4", "block"), 4);
  for (const char* bad : {"0", "-2", "2.5", "x", "5000"}) {
    try {
      parseBlockSize(bad, "planning.block");
      FAIL() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("planning.block: expected auto or a whole number"), std::string::npos) << e.what();
    }
  }
}

// A team larger than the policy's C_l = 20 plans too (each robot sees its nearest peers) and gets
// a valid plan.
TEST(DodgePlanner, PlansForMoreRobotsThanThePolicysSlots) {
  const auto path = untrainedPolicy();
  const DodgePlanner planner(DodgeOptions{path, false});
  const map::Terrain t = map::generateTerrain({14, 13, 1, 26});
  const Partition p = planner.plan({&t.grid, t.starts, 1});
  EXPECT_TRUE(computeMetrics(t.grid, p).full_coverage);
  const map::CellGraph graph(t.grid);
  for (std::size_t k = 0; k < p.subareas.size(); ++k) {
    EXPECT_TRUE(std::binary_search(p.subareas[k].cells.begin(), p.subareas[k].cells.end(), t.starts[k])) << k;
    EXPECT_TRUE(graph.isConnected(p.subareas[k].cells)) << k;
  }
  std::filesystem::remove(path);
}

TEST(DodgePlanner, AMissingPolicyIsNamed) {
  try {
    DodgePlanner planner(DodgeOptions{"/nonexistent/x.policy", false});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.policy"), std::string::npos);
  }
}

}  // namespace
}  // namespace dodge::policy
