// Properties every planner promises: full coverage, subareas each connected and holding its
// robot's start, disjoint for the partition planners (MFC's and AWSTC's trees may share path
// cells); and the shared input checks.
#include <gtest/gtest.h>

#include <algorithm>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/plan/registry.hpp"
#include "dodge/planners/registry.hpp"

namespace dodge::plan {
namespace {

testing::AssertionResult isValidPartition(const Problem& problem, const Partition& partition, bool disjoint = true) {
  const map::CellGrid& g = *problem.grid;
  if (partition.subareas.size() != problem.starts.size()) {
    return testing::AssertionFailure() << partition.subareas.size() << " subareas for " << problem.starts.size() << " robots";
  }
  std::vector<int> owner(static_cast<std::size_t>(g.size()), -1);
  const map::CellGraph graph(g);
  for (std::size_t k = 0; k < partition.subareas.size(); ++k) {
    const auto& cells = partition.subareas[k].cells;
    if (std::adjacent_find(cells.begin(), cells.end(), std::greater_equal<>()) != cells.end()) {
      return testing::AssertionFailure() << "robot " << k << ": cells not sorted and unique";
    }
    if (!std::binary_search(cells.begin(), cells.end(), problem.starts[k])) {
      return testing::AssertionFailure() << "robot " << k << ": subarea lacks its start " << problem.starts[k];
    }
    for (map::CellId c : cells) {
      if (g.blocked(c)) return testing::AssertionFailure() << "robot " << k << ": holds blocked cell " << c;
      auto& o = owner[static_cast<std::size_t>(c)];
      if (o >= 0 && disjoint) return testing::AssertionFailure() << "cell " << c << " held by robots " << o << " and " << k;
      o = static_cast<int>(k);
    }
    if (!graph.isConnected(cells)) return testing::AssertionFailure() << "robot " << k << ": subarea not connected";
  }
  for (map::CellId c = 0; c < g.size(); ++c) {
    if (g.isFree(c) && owner[static_cast<std::size_t>(c)] < 0) return testing::AssertionFailure() << "free cell " << c << " uncovered";
  }
  return testing::AssertionSuccess();
}

struct PlannerCase {
  std::string name;
  bool disjoint;  // subareas never share a cell
};

class EveryPlanner : public testing::TestWithParam<PlannerCase> {};

TEST_P(EveryPlanner, FullCoverageConnectedSubareasHoldingStarts) {
  const auto planner = planners::registry().make(GetParam().name);
  EXPECT_EQ(planner->name(), GetParam().name);
  struct Case {
    int rows, cols, robots;
    std::uint64_t seed;
  };
  for (const Case& c : {Case{10, 10, 3, 1}, Case{20, 20, 4, 2}, Case{15, 31, 7, 3}, Case{30, 30, 12, 4}}) {
    const map::Terrain t = map::generateTerrain({c.rows, c.cols, c.seed, c.robots});
    const Problem problem{&t.grid, t.starts, c.seed};
    const Partition p = planner->plan(problem);
    ASSERT_TRUE(isValidPartition(problem, p, GetParam().disjoint)) << c.rows << "x" << c.cols << " seed " << c.seed;
    const Metrics m = computeMetrics(t.grid, p);
    EXPECT_TRUE(m.full_coverage);
    if (GetParam().disjoint) {
      EXPECT_EQ(m.overlap_cells, 0);
    }
    EXPECT_GE(m.ratio, 1.0);
    // Every robot gets work: a ratio of m would mean one robot covers everything.
    EXPECT_LT(m.ratio, c.robots) << c.rows << "x" << c.cols << " seed " << c.seed;
    // Same problem, same plan.
    const Partition again = planner->plan(problem);
    for (std::size_t k = 0; k < p.subareas.size(); ++k) EXPECT_EQ(p.subareas[k].cells, again.subareas[k].cells);
  }
}

TEST_P(EveryPlanner, HandlesASingleRobotAndAMapWithWalls) {
  const auto planner = planners::registry().make(GetParam().name);
  const bool disjoint = GetParam().disjoint;
  const map::LoadedMap m = map::parseTextMap(
      "0...#....\n"
      "....#..1.\n"
      "....#....\n"
      ".........\n", "walls");
  Problem problem{&m.grid, {m.grid.id(m.starts[0].cell), m.grid.id(m.starts[1].cell)}, 1};
  EXPECT_TRUE(isValidPartition(problem, planner->plan(problem), disjoint));
  problem.starts.resize(1);
  const Partition one = planner->plan(problem);
  ASSERT_TRUE(isValidPartition(problem, one, disjoint));
  EXPECT_EQ(static_cast<int>(one.subareas[0].cells.size()), m.grid.freeCount());
}

// Every planner but dodge, which needs a policy and has its own tests.
INSTANTIATE_TEST_SUITE_P(Planners, EveryPlanner,
                         testing::Values(PlannerCase{"voronoi", true}, PlannerCase{"darp", true}, PlannerCase{"mfc", false},
                                         PlannerCase{"awstc", false}),
                         [](const testing::TestParamInfo<PlannerCase>& p) { return p.param.name; });

TEST_P(EveryPlanner, RejectsAnInvalidProblem) {
  const map::CellGrid g = map::parseTextMap("..#\n###\n..#\n", "split").grid;
  EXPECT_THROW(planners::registry().make(GetParam().name)->plan({&g, {0}, 1}), PlanningError);
}

// Voronoi: ties go to the lower robot index. On a 1x5 corridor with robots at both ends the
// middle cell is equidistant.
TEST(VoronoiPlanner, TiesGoToTheLowerIndex) {
  const map::CellGrid g = map::parseTextMap(".....\n", "corridor").grid;
  const Problem problem{&g, {4, 0}, 1};
  const Partition p = planners::registry().make("voronoi")->plan(problem);
  EXPECT_EQ(p.subareas[0].cells, (std::vector<map::CellId>{2, 3, 4}));
  EXPECT_EQ(p.subareas[1].cells, (std::vector<map::CellId>{0, 1}));
}

std::string planError(const Problem& problem) {
  try {
    validateProblem(problem);
  } catch (const PlanningError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ValidateProblem, NamesEachViolation) {
  const map::CellGrid g = map::parseTextMap("..#\n###\n..#\n", "split").grid;
  EXPECT_EQ(planError({&g, {}, 1}), "plan: robots: expected at least 1, found 0");
  EXPECT_EQ(planError({&g, {2}, 1}), "plan: robot 0: start cell (0, 2) is blocked");
  EXPECT_EQ(planError({&g, {0, 0}, 1}), "plan: robot 1: start cell (0, 0) is also robot 0's start");
  EXPECT_EQ(planError({&g, {0, 42}, 1}), "plan: robot 1: start 42 is off the 3x3 grid");
  EXPECT_NE(planError({&g, {0}, 1}).find("free cell (2, 0) cannot be reached from any robot's start"), std::string::npos);
  EXPECT_EQ(planError({&g, {0, 6}, 1}), "no error");
}

TEST(PlannerRegistry, UnknownNameListsTheKnownOnes) {
  try {
    planners::registry().make("magic");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "planner: expected one of voronoi, darp, mfc, awstc, dodge, found 'magic'");
  }
}

TEST(PlannerRegistry, EveryPlannerHasASummaryAndNamesItself) {
  const auto names = planners::registry().names();
  EXPECT_EQ(names, (std::vector<std::string>{"voronoi", "darp", "mfc", "awstc", "dodge"}));
  for (const auto& p : planners::registry().planners()) {
    EXPECT_FALSE(p.summary.empty()) << p.name;
    for (const auto& o : p.options) EXPECT_FALSE(o.help.empty()) << p.name << " " << o.name;
  }
  EXPECT_NE(planners::registry().at("dodge").option("keep-overlap"), nullptr);
  EXPECT_EQ(planners::registry().at("darp").option("keep-overlap"), nullptr);
}

PlannerInfo fixed(std::string name, std::vector<OptionSpec> options = {}) {
  return {std::move(name), "test", std::move(options), [](const OptionValues&) { return planners::registry().make("voronoi"); }};
}

TEST(PlannerRegistry, RefusesANameTwiceAndAnOptionOfAnotherKind) {
  PlannerRegistry r;
  r.add(fixed("a", {{"level", OptionSpec::Kind::kInteger, "N", {"x"}, 1, 3}}));
  EXPECT_THROW(r.add(fixed("a")), std::logic_error);
  EXPECT_THROW(r.add(fixed("b", {{"level", OptionSpec::Kind::kSwitch, "", {"x"}}})), std::logic_error);
  r.add(fixed("b", {{"level", OptionSpec::Kind::kInteger, "N", {"y"}, 1, 9}, {"fast", OptionSpec::Kind::kSwitch, "", {"z"}}}));
  ASSERT_EQ(r.allOptions().size(), 2U);
  EXPECT_EQ(r.allOptions()[0].help, std::vector<std::string>{"x"});  // the first declaration
  EXPECT_EQ(r.names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r.find("c"), nullptr);
}

TEST(OptionValues, KeepsEachKindApart) {
  OptionValues v;
  v.setSwitch("fast");
  v.setText("file", "x.policy");
  v.setInteger("level", 3);
  EXPECT_TRUE(v.has("fast"));
  EXPECT_FALSE(v.has("slow"));
  EXPECT_EQ(v.text("file"), "x.policy");
  EXPECT_EQ(v.integer("level"), 3);
  EXPECT_EQ(v.integer("missing"), std::nullopt);
  EXPECT_THROW((void)v.text("level"), std::logic_error);
  EXPECT_THROW((void)v.integer("file"), std::logic_error);
}

}  // namespace
}  // namespace dodge::plan
