#include "dodge/plan/planner.hpp"

#include <string>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {
namespace {

std::string cellText(const map::CellGrid& grid, map::CellId id) { return "cell " + map::cellText(grid.cell(id)); }

}  // namespace

void validateProblem(const Problem& problem) {
  if (problem.grid == nullptr) throw PlanningError("plan: no grid given");
  const map::CellGrid& grid = *problem.grid;
  if (problem.starts.empty()) throw PlanningError("plan: robots: expected at least 1, found 0");
  std::vector<int> robot_at(static_cast<std::size_t>(grid.size()), -1);
  for (std::size_t k = 0; k < problem.starts.size(); ++k) {
    const map::CellId s = problem.starts[k];
    if (s < 0 || s >= grid.size()) {
      throw PlanningError("plan: robot " + std::to_string(k) + ": start " + std::to_string(s) + " is off the " +
                          std::to_string(grid.rows()) + "x" + std::to_string(grid.cols()) + " grid");
    }
    if (grid.blocked(s)) throw PlanningError("plan: robot " + std::to_string(k) + ": start " + cellText(grid, s) + " is blocked");
    auto& other = robot_at[static_cast<std::size_t>(s)];
    if (other >= 0) {
      throw PlanningError("plan: robot " + std::to_string(k) + ": start " + cellText(grid, s) + " is also robot " +
                          std::to_string(other) + "'s start");
    }
    other = static_cast<int>(k);
  }
  const map::CellGraph graph(grid);
  const std::vector<int> d = graph.distances(problem.starts);
  for (map::CellId id = 0; id < grid.size(); ++id) {
    if (grid.isFree(id) && d[static_cast<std::size_t>(id)] == map::kUnreachable) {
      throw PlanningError("plan: free " + cellText(grid, id) + " cannot be reached from any robot's start\n"
                          "hint: mark it as an obstacle or put a robot in its region");
    }
  }
}

}  // namespace dodge::plan
