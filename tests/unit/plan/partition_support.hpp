#pragma once
// Helpers for the plan tests (overlap_trim_test, balance_test, tree_planners_test).

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string_view>
#include <vector>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/plan/registry.hpp"

namespace dodge::plan::testing_support {

// A baseline planner by name, from a registry of the baselines alone (the plan library does not
// know the learned planner).
inline std::unique_ptr<Planner> makeBaseline(std::string_view name) {
  static const PlannerRegistry registry = [] {
    PlannerRegistry r;
    registerBaselinePlanners(r);
    return r;
  }();
  return registry.make(name);
}

// Subareas from cell lists in any order (a Partition's are sorted).
inline Partition partitionOf(std::vector<std::vector<map::CellId>> cells) {
  Partition p;
  for (auto& c : cells) {
    std::sort(c.begin(), c.end());
    p.subareas.push_back({std::move(c)});
  }
  return p;
}

// A cross of five cells: robot 0 starts at its left arm and holds the row, robot 1 starts at the
// top arm and holds the column. Both need the hub (1, 1) to reach their far arm.
struct SharedHub {
  map::CellGrid grid = map::parseTextMap(
                           "#.#\n"
                           "...\n"
                           "#.#\n",
                           "cross")
                           .grid;
  std::vector<map::CellId> starts{grid.id({1, 0}), grid.id({0, 1})};
  Partition partition = partitionOf({{grid.id({1, 0}), grid.id({1, 1}), grid.id({1, 2})},
                                     {grid.id({0, 1}), grid.id({1, 1}), grid.id({2, 1})}});
};

// How many subareas hold each cell.
inline std::vector<int> holdersOf(const map::CellGrid& grid, const Partition& p) {
  std::vector<int> holders(static_cast<std::size_t>(grid.size()), 0);
  for (const Subarea& s : p.subareas) {
    for (const map::CellId c : s.cells) ++holders[static_cast<std::size_t>(c)];
  }
  return holders;
}

// What every post-pass keeps: the same cells covered, each subarea sorted, 4-connected and
// holding its start.
inline testing::AssertionResult keepsCoverageAndShape(const map::CellGrid& grid, const std::vector<map::CellId>& starts,
                                                      const Partition& before, const Partition& after) {
  const map::CellGraph graph(grid);
  std::vector<int> covered_before = holdersOf(grid, before);
  std::vector<int> covered_after = holdersOf(grid, after);
  for (int& h : covered_before) h = h > 0 ? 1 : 0;
  for (int& h : covered_after) h = h > 0 ? 1 : 0;
  if (covered_before != covered_after) return testing::AssertionFailure() << "the covered cells changed";
  for (std::size_t k = 0; k < after.subareas.size(); ++k) {
    const auto& a = after.subareas[k].cells;
    if (!std::is_sorted(a.begin(), a.end())) return testing::AssertionFailure() << "robot " << k << ": not sorted";
    if (!std::binary_search(a.begin(), a.end(), starts[k])) return testing::AssertionFailure() << "robot " << k << ": lost its start";
    if (!graph.isConnected(a)) return testing::AssertionFailure() << "robot " << k << ": not connected";
  }
  return testing::AssertionSuccess();
}

}  // namespace dodge::plan::testing_support
