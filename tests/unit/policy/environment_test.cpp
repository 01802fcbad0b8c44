#include "dodge/policy/environment.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "dodge/core/error.hpp"
#include "dodge/map/map_io.hpp"

namespace dodge::policy {
namespace {

// Cells (row-major ids):      robot 0 (id 7) starts at 0, robot 1 (id 3) at 11.
//   0  1  2  3
//   4  #  6  7
//   8  9 10 11
struct Small {
  map::CellGrid grid = map::parseTextMap("....\n.#..\n....\n", "small").grid;
  CoverageEnv env(EnvConfig config = {}) const { return CoverageEnv(grid, {0, 11}, {7, 3}, config); }
};

std::vector<float> featuresOf(const CoverageEnv& env, int robot, int node) {
  std::vector<float> f(static_cast<std::size_t>(env.featureDim()));
  env.nodeFeatures(robot, node, f);
  return f;
}

TEST(CoverageEnv, NodesAreAllCellsPlusTheLazyNode) {
  const Small s;
  const CoverageEnv env = s.env();
  EXPECT_EQ(env.nodes(), 13);
  EXPECT_EQ(env.lazyNode(), 12);
  EXPECT_EQ(env.featureDim(), 3 + 20 + 1);
  for (float v : featuresOf(env, 0, env.lazyNode())) EXPECT_EQ(v, 0.0F);
}

TEST(CoverageEnv, RobotsActInIdOrder) {
  const Small s;
  CoverageEnv env = s.env();
  EXPECT_EQ(env.currentRobot(), 1);  // id 3 before id 7
  env.step(env.lazyNode());
  EXPECT_EQ(env.currentRobot(), 0);
  EXPECT_EQ(env.round(), 1);
  env.step(env.lazyNode());
  EXPECT_EQ(env.round(), 2);
  EXPECT_EQ(env.currentRobot(), 1);
}

// An open 3 x 4 grid: robot 0 (id 0) in the middle at 5, robot 1 (id 1) in the corner at 0,
// robot 2 (id 2) in the far corner at 11.
//   0  1  2  3
//   4  5  6  7
//   8  9 10 11
TEST(CoverageEnv, TheMostHemmedInRobotActsFirstWhenAsked) {
  const map::CellGrid grid = map::parseTextMap("....\n....\n....\n", "open").grid;
  EnvConfig config;
  config.turn_order = TurnOrder::kFewestFreeFirst;
  CoverageEnv env(grid, {5, 0, 11}, {0, 1, 2}, config);
  EXPECT_EQ(env.freeCandidates(0), 4);
  EXPECT_EQ(env.freeCandidates(1), 2);
  EXPECT_EQ(env.freeCandidates(2), 2);
  EXPECT_EQ(env.currentRobot(), 1);  // 2 free candidates, as robot 2, and the lower id
  env.step(1);                       // robot 1: {0, 1}
  EXPECT_EQ(env.currentRobot(), 2);  // 2 free (7, 10) against robot 0's 3 (4, 6, 9)
  env.step(10);                      // robot 2: {10, 11}
  EXPECT_EQ(env.currentRobot(), 0);  // the last of round 1
  EXPECT_EQ(env.round(), 1);
  env.step(6);  // robot 0: {5, 6}; free: robot 0 4, 2, 7, 9 (4); robot 1 2, 4 (2); robot 2 7, 9 (2)
  EXPECT_EQ(env.round(), 2);
  EXPECT_EQ(env.currentRobot(), 1);
  env.step(2);  // robot 1: {0, 1, 2}; free: robot 0 4, 7, 9 (3), robot 2 still 7, 9 (2)
  EXPECT_EQ(env.freeCandidates(0), 3);
  EXPECT_EQ(env.currentRobot(), 2);
  // A robot with no free candidate acts after every other, though 0 is the fewest.
  const map::CellGrid strip = map::parseTextMap(".#...\n", "strip").grid;
  CoverageEnv boxed(strip, {0, 2}, {0, 1}, config);
  EXPECT_EQ(boxed.freeCandidates(0), 0);
  EXPECT_EQ(boxed.currentRobot(), 1);
  // The paper's order is the default.
  const CoverageEnv by_id(grid, {5, 0, 11}, {0, 1, 2}, EnvConfig{});
  EXPECT_EQ(by_id.currentRobot(), 0);
  EXPECT_EQ(parseTurnOrder("fewest-free", "f"), TurnOrder::kFewestFreeFirst);
  EXPECT_STREQ(toString(TurnOrder::kIds), "ids");
  EXPECT_THROW(parseTurnOrder("random", "turn-order"), UsageError);
}

TEST(CoverageEnv, CandidatesAreFreeCellsNextToTheSubareaIncludingOthersCells) {
  const Small s;
  CoverageEnv env = s.env();
  std::vector<int> c;
  env.candidates(0, c);
  EXPECT_EQ(c, (std::vector<int>{1, 4}));
  env.candidates(1, c);
  EXPECT_EQ(c, (std::vector<int>{7, 10}));
  env.step(7);   // robot 1 takes 7
  env.step(1);   // robot 0 takes 1
  env.candidates(0, c);
  EXPECT_EQ(c, (std::vector<int>{2, 4}));  // 5 is an obstacle
  env.step(3);   // robot 1 takes 3 (via 7)
  env.step(2);   // robot 0 takes 2
  env.candidates(0, c);
  EXPECT_EQ(c, (std::vector<int>{3, 4, 6}));  // 3 is robot 1's and stays a candidate
}

TEST(CoverageEnv, ApfFollowsEquationThree) {
  const Small s;
  const CoverageEnv env = s.env();
  // Geodesic distance 0 -> 11 is 5; each start scores 1 + 1/6, the maximum, so w(start) = 1.
  EXPECT_FLOAT_EQ(featuresOf(env, 0, 0)[2], 1.0F);
  EXPECT_FLOAT_EQ(featuresOf(env, 0, 11)[2], 1.0F);
  // Cell 1: distances 1 and 4 -> (1/2 + 1/5) / (7/6) = 0.6.
  EXPECT_NEAR(featuresOf(env, 0, 1)[2], 0.6F, 1e-6);
  EXPECT_EQ(featuresOf(env, 0, 5)[2], 0.0F);  // obstacle
  EnvConfig off;
  off.use_apf = false;
  EXPECT_EQ(featuresOf(s.env(off), 0, 1)[2], 0.0F);
}

TEST(CoverageEnv, PositionsAreRelativeToTheAgentsStart) {
  const Small s;
  const CoverageEnv env = s.env();
  const auto f0 = featuresOf(env, 0, 11);  // robot 0 sees cell (2, 3) from (0, 0); scale 1/4
  EXPECT_FLOAT_EQ(f0[0], 0.75F);
  EXPECT_FLOAT_EQ(f0[1], 0.5F);
  const auto f1 = featuresOf(env, 1, 0);   // robot 1 sees (0, 0) from (2, 3)
  EXPECT_FLOAT_EQ(f1[0], -0.75F);
  EXPECT_FLOAT_EQ(f1[1], -0.5F);
}

TEST(CoverageEnv, OccupancyIsMultiHotByIdWithAnObstacleSlot) {
  const Small s;
  CoverageEnv env = s.env();
  auto f = featuresOf(env, 0, 11);
  EXPECT_EQ(f[3 + 3], 1.0F);  // robot id 3 holds its start
  EXPECT_EQ(f[3 + 7], 0.0F);
  EXPECT_EQ(featuresOf(env, 0, 5)[3 + 20], 1.0F);  // obstacle slot C_l
  EXPECT_EQ(featuresOf(env, 0, 6)[3 + 20], 0.0F);
  // Both robots hold cell 3: two bits.
  env.step(7);
  env.step(1);
  env.step(3);
  env.step(2);
  env.step(env.lazyNode());
  env.step(3);
  f = featuresOf(env, 1, 3);
  EXPECT_EQ(f[3 + 3], 1.0F);
  EXPECT_EQ(f[3 + 7], 1.0F);
  std::vector<float> all(static_cast<std::size_t>(env.nodes() * env.featureDim()));
  env.features(1, all);
  for (int k = 0; k < env.featureDim(); ++k) EXPECT_EQ(all[static_cast<std::size_t>(3 * env.featureDim() + k)], f[static_cast<std::size_t>(k)]);
}

TEST(CoverageEnv, HorizonAndRewardFollowTheTrainingRules) {
  const Small s;
  EnvConfig training;
  training.training_horizon = true;
  CoverageEnv env = s.env(training);
  EXPECT_EQ(env.horizon(), 5);  // ceil((11 free - 2 starts) / 2)
  EXPECT_DOUBLE_EQ(env.reward(), -9.0);  // nine free cells uncovered
  env.step(7);
  env.step(1);
  env.step(3);
  env.step(2);
  env.step(env.lazyNode());
  env.step(3);  // overlap with robot 1
  EXPECT_EQ(env.overlap(), 1);
  EXPECT_EQ(env.uncovered(), 5);  // 4 6 8 9 10
  EXPECT_DOUBLE_EQ(env.reward(), -6.0);
  int decisions = 6;
  while (!env.done()) {
    env.step(env.lazyNode());
    ++decisions;
  }
  EXPECT_EQ(decisions, 2 * env.horizon());
  EXPECT_EQ(env.round(), env.horizon() + 1);
}

TEST(CoverageEnv, DeploymentStopsAtFullCoverage) {
  const map::CellGrid grid = map::parseTextMap("....\n", "line").grid;
  CoverageEnv env(grid, {0, 3}, {0, 1}, EnvConfig{});
  env.step(1);
  EXPECT_FALSE(env.done());
  env.step(2);
  EXPECT_TRUE(env.done());
  EXPECT_TRUE(env.fullCoverage());
  EXPECT_EQ(env.partition().subareas[1].cells, (std::vector<int>{2, 3}));
  EXPECT_THROW(env.step(env.lazyNode()), std::invalid_argument);
}

TEST(CoverageEnv, IllegalActionsThrowAndChangeNothing) {
  const Small s;
  CoverageEnv env = s.env();
  EXPECT_THROW(env.step(5), std::invalid_argument);   // obstacle
  EXPECT_THROW(env.step(0), std::invalid_argument);   // not adjacent to robot 1
  EXPECT_THROW(env.step(11), std::invalid_argument);  // already its own
  EXPECT_THROW(env.step(99), std::invalid_argument);
  EXPECT_EQ(env.currentRobot(), 1);
  EXPECT_EQ(env.uncovered(), 9);
  EXPECT_EQ(env.chosen(1).size(), 1U);
}

TEST(CoverageEnv, PotentialNodesReachWithinLookaheadOutsideTheSubarea) {
  const Small s;
  const CoverageEnv env = s.env();
  std::vector<int> p;
  env.potentialNodes(0, 1, p);  // from 1 within 2 steps, not through 0 (robot 0's) or 5 (obstacle)
  std::sort(p.begin(), p.end());
  EXPECT_EQ(p, (std::vector<int>{2, 3, 6}));
  env.potentialNodes(0, 4, p);
  std::sort(p.begin(), p.end());
  EXPECT_EQ(p, (std::vector<int>{8, 9}));
}

// With lookahead_side, f is the grid's longer side over it, rounded, at least 1; without, the
// fixed lookahead.
TEST(CoverageEnv, TheLookaheadFollowsTheGridsSizeWhenAsked) {
  EnvConfig c;
  c.lookahead = 3;
  EXPECT_EQ(lookaheadFor(c, 20, 40), 3);
  c.lookahead_side = 4;
  EXPECT_EQ(lookaheadFor(c, 20, 20), 5);
  EXPECT_EQ(lookaheadFor(c, 40, 12), 10);
  EXPECT_EQ(lookaheadFor(c, 49, 49), 12);  // 12.25
  EXPECT_EQ(lookaheadFor(c, 10, 10), 3);   // 2.5 rounds up
  EXPECT_EQ(lookaheadFor(c, 1, 1), 1);
  const map::CellGrid grid(1, 12, std::vector<std::uint8_t>(12, 0));
  const CoverageEnv env(grid, {0}, {0}, c);
  EXPECT_EQ(env.lookahead(), 3);
  std::vector<int> p;
  env.potentialNodes(0, 1, p);  // cells 2, 3, 4: three steps along the row
  EXPECT_EQ(p, (std::vector<int>{2, 3, 4}));
}

TEST(CoverageEnv, RejectsIdsOutsideCapacity) {
  const Small s;
  EXPECT_THROW(CoverageEnv(s.grid, {0, 11}, {0, 20}, EnvConfig{}), PlanningError);
  EXPECT_THROW(CoverageEnv(s.grid, {0, 11}, {2, 2}, EnvConfig{}), PlanningError);
}

// More robots than C_l: robot r sees itself and its C_l - 1 nearest robots in slots 0..C_l - 1 by
// id order, and the others' cells as obstacles; without wide_teams such ids are refused.
TEST(CoverageEnv, WideTeamsSeeTheirNearestPeersInTheSlots) {
  const map::CellGrid grid(1, 6, std::vector<std::uint8_t>(6, 0));
  EnvConfig c;
  c.max_robots = 2;
  EXPECT_THROW(CoverageEnv(grid, {0, 1, 5}, {0, 1, 2}, c), PlanningError);
  c.wide_teams = true;
  const CoverageEnv env(grid, {0, 1, 5}, {0, 1, 2}, c);
  std::vector<float> f(static_cast<std::size_t>(env.featureDim()));
  const auto slots = [&](int robot, int cell) {
    env.nodeFeatures(robot, cell, f);
    return std::vector<float>(f.begin() + kPositionFeatures, f.end());
  };
  // Robot 0 (cell 0) sees robot 1 (cell 1) as its peer; robot 2 (cell 5) is an obstacle to it.
  EXPECT_EQ(slots(0, 0), (std::vector<float>{1, 0, 0}));
  EXPECT_EQ(slots(0, 1), (std::vector<float>{0, 1, 0}));
  EXPECT_EQ(slots(0, 5), (std::vector<float>{0, 0, 1}));
  // Robot 2's nearest is robot 1: slots by id, 1 then 2; robot 0 is an obstacle to it.
  EXPECT_EQ(slots(2, 5), (std::vector<float>{0, 1, 0}));
  EXPECT_EQ(slots(2, 1), (std::vector<float>{1, 0, 0}));
  EXPECT_EQ(slots(2, 0), (std::vector<float>{0, 0, 1}));
}

// A coarse grid's block can hold two starts: with shared_starts both robots hold it from the
// start and it counts as overlap; without, it is refused as before.
TEST(CoverageEnv, SharedStartsAreHeldByBothWhenAllowed) {
  const Small s;
  EXPECT_THROW(CoverageEnv(s.grid, {0, 0}, {0, 1}, EnvConfig{}), PlanningError);
  EnvConfig shared;
  shared.shared_starts = true;
  const CoverageEnv env(s.grid, {0, 0}, {0, 1}, shared);
  EXPECT_TRUE(env.holds(0, 0));
  EXPECT_TRUE(env.holds(1, 0));
  EXPECT_EQ(env.holders(0), 2);
  EXPECT_EQ(env.overlap(), 1);
  EXPECT_EQ(env.uncovered(), s.grid.freeCount() - 1);
}

}  // namespace
}  // namespace dodge::policy
