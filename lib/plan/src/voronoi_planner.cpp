#include "dodge/plan/voronoi_planner.hpp"

#include <limits>

#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {

Partition VoronoiPlanner::plan(const Problem& problem) const {
  validateProblem(problem);
  const map::CellGrid& grid = *problem.grid;
  const map::CellGraph graph(grid);
  const auto n = static_cast<std::size_t>(grid.size());
  std::vector<int> best(n, std::numeric_limits<int>::max());
  std::vector<int> owner(n, -1);
  std::vector<int> dist;
  std::vector<map::CellId> queue;
  for (std::size_t k = 0; k < problem.starts.size(); ++k) {
    graph.distances(std::span<const map::CellId>(&problem.starts[k], 1), {}, dist, queue);
    for (std::size_t id = 0; id < n; ++id) {
      // Strictly smaller: robots are visited in index order, so ties stay with the lower index.
      if (dist[id] != map::kUnreachable && dist[id] < best[id]) {
        best[id] = dist[id];
        owner[id] = static_cast<int>(k);
      }
    }
  }
  Partition partition;
  partition.subareas.resize(problem.starts.size());
  for (std::size_t id = 0; id < n; ++id) {
    if (owner[id] >= 0) partition.subareas[static_cast<std::size_t>(owner[id])].cells.push_back(static_cast<map::CellId>(id));
  }
  return partition;
}

}  // namespace dodge::plan
