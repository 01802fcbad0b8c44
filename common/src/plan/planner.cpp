#include "dodge/plan/planner.hpp"

#include <algorithm>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/plan/awstc_planner.hpp"
#include "dodge/plan/darp_planner.hpp"
#include "dodge/plan/dodge_planner.hpp"
#include "dodge/plan/mfc_planner.hpp"
#include "dodge/plan/voronoi_planner.hpp"

namespace dodge::plan {
namespace {

std::string cellText(const map::CellGrid& grid, map::CellId id) {
  const map::Cell c = grid.cell(id);
  return "cell (" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
}

}  // namespace

std::vector<std::string> plannerNames() { return {"voronoi", "darp", "mfc", "awstc", "dodge"}; }

std::unique_ptr<Planner> makePlanner(std::string_view name, const PlannerSettings& settings) {
  if (name == "voronoi") return std::make_unique<VoronoiPlanner>();
  if (name == "darp") return std::make_unique<DarpPlanner>();
  if (name == "mfc") return std::make_unique<MfcPlanner>();
  if (name == "awstc") return std::make_unique<AwstcPlanner>();
  if (name == "dodge") return std::make_unique<DodgePlanner>(DodgeOptions{settings.policy, settings.sample, settings.keep_overlap, settings.balance, settings.threads});
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw UsageError("--planner: expected one of " + known + ", found '" + std::string(name) + "'");
}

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
