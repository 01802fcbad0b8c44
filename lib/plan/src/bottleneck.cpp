#include "dodge/plan/bottleneck.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {

double BottleneckBound::ratio() const {
  return free_cells == 0 ? 0.0 : static_cast<double>(cells) * robots / free_cells;
}

BottleneckBound bottleneckBound(const map::CellGrid& grid, std::span<const map::CellId> starts) {
  if (starts.empty()) throw std::invalid_argument("bottleneckBound: expected at least one start");
  const map::CellGraph graph(grid);
  const auto n = static_cast<std::size_t>(grid.size());
  std::vector<int> is_start(n, 0);
  for (const map::CellId s : starts) {
    if (s < 0 || static_cast<std::size_t>(s) >= n || !grid.isFree(s))
      throw std::invalid_argument("bottleneckBound: start off the grid or blocked");
    is_start[static_cast<std::size_t>(s)] = 1;
  }
  // Depth-first from the first start: discovery order, low link, subtree size and starts.
  std::vector<int> disc(n, -1), low(n, 0), size(n, 1), held(n, 0);
  // Per cell: the start-free cells of the children its removal cuts off.
  std::vector<int> free_behind(n, 0);
  std::vector<std::pair<map::CellId, int>> stack;  // (cell, next neighbour direction)
  std::vector<map::CellId> parent(n, map::kNoCell);
  int time = 0;
  const map::CellId root = starts[0];
  disc[static_cast<std::size_t>(root)] = low[static_cast<std::size_t>(root)] = time++;
  stack.emplace_back(root, 0);
  while (!stack.empty()) {
    auto& [v, dir] = stack.back();
    const auto vv = static_cast<std::size_t>(v);
    if (dir < 4) {
      const map::CellId u = graph.neighbours(v)[static_cast<std::size_t>(dir++)];
      if (u == map::kNoCell) continue;
      const auto uu = static_cast<std::size_t>(u);
      if (disc[uu] < 0) {
        parent[uu] = v;
        disc[uu] = low[uu] = time++;
        stack.emplace_back(u, 0);
      } else if (u != parent[vv]) {
        low[vv] = std::min(low[vv], disc[uu]);
      }
      continue;
    }
    held[vv] += is_start[vv];
    const map::CellId p = parent[vv];
    stack.pop_back();
    if (p == map::kNoCell) continue;
    const auto pp = static_cast<std::size_t>(p);
    low[pp] = std::min(low[pp], low[vv]);
    size[pp] += size[vv];
    held[pp] += held[vv];
    // v's subtree is a part of its own once p is gone.
    if (low[vv] >= disc[pp] && held[vv] == 0) free_behind[pp] += size[vv];
  }
  BottleneckBound bound;
  bound.free_cells = size[static_cast<std::size_t>(root)];
  bound.robots = static_cast<int>(starts.size());
  bound.cells = (bound.free_cells + bound.robots - 1) / bound.robots;
  // The part of the map towards the root once v is gone holds the root, a start: only the parts
  // cut off below v can be start-free.
  for (std::size_t v = 0; v < n; ++v) {
    if (disc[v] < 0) continue;
    const int behind = free_behind[v];
    if (behind > 0 && behind + 1 > bound.cells) {
      bound.cells = behind + 1;
      bound.behind = behind;
      bound.passage = static_cast<map::CellId>(v);
    }
  }
  return bound;
}

}  // namespace dodge::plan
