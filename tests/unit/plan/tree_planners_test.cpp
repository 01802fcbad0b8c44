// MFC and AWSTC, the tree-growing baselines: what sets each apart. What every planner
// promises (coverage, connected subareas holding their starts) is in planners_test.
#include <gtest/gtest.h>

#include <algorithm>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/awstc_planner.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/plan/mfc_planner.hpp"
#include "dodge/plan/planner.hpp"
#include "partition_support.hpp"

namespace dodge::plan {
namespace {

// Two robots at the ends of a 1x10 corridor: the forest splits it 5/5 with no connecting path,
// the best any planner can do.
TEST(MfcPlanner, SplitsACorridorEvenly) {
  const map::CellGrid g = map::parseTextMap("..........\n", "corridor").grid;
  const MfcResult r = MfcPlanner().solve({&g, {0, 9}, 1});
  EXPECT_EQ(r.partition.subareas[0].cells, (std::vector<map::CellId>{0, 1, 2, 3, 4}));
  EXPECT_EQ(r.partition.subareas[1].cells, (std::vector<map::CellId>{5, 6, 7, 8, 9}));
}

// Both robots in one corner of an open room: the BFS forest gives robot 1 all but column 0
// (28 of 32 cells, as Voronoi does), so the bound must cut a component off and hand it to
// robot 0 over a connecting path.
TEST(MfcPlanner, HandsACutComponentToAnotherRobot) {
  const map::CellGrid g = map::parseTextMap(
      "........\n"
      "........\n"
      "........\n"
      "........\n", "room").grid;
  const MfcResult r = MfcPlanner().solve({&g, {0, 1}, 1});
  EXPECT_GE(r.components, 1);
  const Metrics m = computeMetrics(g, r.partition);
  EXPECT_TRUE(m.full_coverage);
  const Metrics voronoi = computeMetrics(g, testing_support::makeBaseline("voronoi")->plan({&g, {0, 1}, 1}));
  EXPECT_EQ(voronoi.max, 4 * 28);
  EXPECT_LE(m.max, 4 * 20);
}

// AWSTC only overlaps when a robot is walled in by its partners while it is still short of
// ceil(F / m): on an open room with spread starts it tiles without overlap.
TEST(AwstcPlanner, OpenRoomWithSpreadStartsHasNoOverlapAndIsBalanced) {
  const map::CellGrid g = map::parseTextMap(
      "0..........1\n"
      "............\n"
      "............\n"
      "............\n"
      "............\n"
      "2..........3\n", "room").grid;
  const Partition p = AwstcPlanner().plan({&g, {g.id({0, 0}), g.id({0, 11}), g.id({5, 0}), g.id({5, 11})}, 1});
  const Metrics m = computeMetrics(g, p);
  EXPECT_TRUE(m.full_coverage);
  EXPECT_EQ(m.overlap_cells, 0);
  EXPECT_DOUBLE_EQ(m.ratio, 1.0);
}

TEST(AwstcPlanner, RejectsBadOptions) {
  try {
    AwstcPlanner(AwstcOptions{-1.0, 8});
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "awstc: partner_weight: expected a finite number >= 0, found -1.000000");
  }
  EXPECT_THROW(AwstcPlanner(AwstcOptions{1.0, -2}), UsageError);
}

}  // namespace
}  // namespace dodge::plan
