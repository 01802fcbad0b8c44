#include "dodge/policy/dodge_planner.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/map/terrain.hpp"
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

TEST(DodgePlanner, RefusesMoreRobotsThanThePolicyHandles) {
  const auto path = untrainedPolicy();
  const DodgePlanner planner(DodgeOptions{path, false});
  const map::Terrain t = map::generateTerrain({5, 5, 1, 21});
  try {
    planner.plan({&t.grid, t.starts, 1});
    FAIL();
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("handles at most 20 robots (C_l), found 21"), std::string::npos) << e.what();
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
