#include "dodge/plan/overlap_trim.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {
namespace {

// Cut cells (articulation points) of the 4-connected subgraph induced by one subarea, by
// Tarjan's low-link DFS from the robot's start, iterative so large subareas cannot overflow the
// stack. Cells the DFS does not reach are reported as cuts: they are never dropped.
class CutCells {
 public:
  explicit CutCells(const map::CellGraph& graph) : graph_(graph), local_(static_cast<std::size_t>(graph.size()), -1) {}

  // cut()[k] says whether cells[k] is a cut cell.
  void find(const std::vector<map::CellId>& cells, map::CellId start) {
    const std::size_t n = cells.size();
    for (std::size_t k = 0; k < n; ++k) local_[static_cast<std::size_t>(cells[k])] = static_cast<int>(k);
    disc_.assign(n, -1);
    low_.assign(n, 0);
    parent_.assign(n, -1);
    cut_.assign(n, 1);
    const int root = local_[static_cast<std::size_t>(start)];
    if (root >= 0) walk(cells, root);
    for (const map::CellId c : cells) local_[static_cast<std::size_t>(c)] = -1;
  }

  bool cut(std::size_t k) const { return cut_[k] != 0; }

 private:
  void walk(const std::vector<map::CellId>& cells, int root) {
    int time = 0;
    int root_children = 0;
    stack_.clear();
    disc_[static_cast<std::size_t>(root)] = low_[static_cast<std::size_t>(root)] = time++;
    stack_.emplace_back(root, 0);
    while (!stack_.empty()) {
      auto& [u, dir] = stack_.back();
      const auto uu = static_cast<std::size_t>(u);
      if (dir < 4) {
        const map::CellId nb = graph_.neighbours(cells[uu])[static_cast<std::size_t>(dir++)];
        if (nb == map::kNoCell) continue;
        const int v = local_[static_cast<std::size_t>(nb)];
        if (v < 0) continue;
        const auto vv = static_cast<std::size_t>(v);
        if (disc_[vv] < 0) {
          parent_[vv] = u;
          disc_[vv] = low_[vv] = time++;
          if (u == root) ++root_children;
          stack_.emplace_back(v, 0);  // invalidates u and dir; they are not used again this pass
        } else if (v != parent_[uu]) {
          low_[uu] = std::min(low_[uu], disc_[vv]);
        }
        continue;
      }
      const int done = u;
      stack_.pop_back();
      const int p = parent_[static_cast<std::size_t>(done)];
      if (p >= 0) low_[static_cast<std::size_t>(p)] = std::min(low_[static_cast<std::size_t>(p)], low_[static_cast<std::size_t>(done)]);
    }
    // A reached cell other than the root is a cut when some child's subtree cannot climb above it.
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (disc_[k] >= 0) cut_[k] = 0;
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const int p = parent_[k];
      if (p < 0 || p == root) continue;
      if (low_[k] >= disc_[static_cast<std::size_t>(p)]) cut_[static_cast<std::size_t>(p)] = 1;
    }
    cut_[static_cast<std::size_t>(root)] = root_children > 1 ? 1 : 0;
  }

  const map::CellGraph& graph_;
  std::vector<int> local_;  // grid cell -> index in the subarea, -1 outside
  std::vector<int> disc_, low_, parent_;
  std::vector<std::uint8_t> cut_;
  std::vector<std::pair<int, int>> stack_;  // (cell index, next neighbour direction)
};

}  // namespace

int trimOverlaps(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition) {
  auto& subareas = partition.subareas;
  const std::size_t m = subareas.size();
  if (starts.size() != m) {
    throw std::invalid_argument("trimOverlaps: " + std::to_string(starts.size()) + " starts for " + std::to_string(m) +
                                " subareas");
  }
  std::vector<int> holders(static_cast<std::size_t>(grid.size()), 0);
  for (const Subarea& s : subareas) {
    for (const map::CellId c : s.cells) {
      if (c < 0 || c >= grid.size()) throw std::invalid_argument("trimOverlaps: cell " + std::to_string(c) + " is off the grid");
      ++holders[static_cast<std::size_t>(c)];
    }
  }
  const map::CellGraph graph(grid);
  CutCells cuts(graph);
  std::vector<std::size_t> order(m);
  int dropped = 0;
  for (;;) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return subareas[a].cells.size() > subareas[b].cells.size(); });
    bool dropped_one = false;
    for (const std::size_t r : order) {
      std::vector<map::CellId>& cells = subareas[r].cells;
      const map::CellId start = starts[r];
      const auto shared = [&](map::CellId c) { return c != start && holders[static_cast<std::size_t>(c)] > 1; };
      if (std::none_of(cells.begin(), cells.end(), shared)) continue;
      cuts.find(cells, start);
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (!shared(cells[k]) || cuts.cut(k)) continue;
        --holders[static_cast<std::size_t>(cells[k])];
        cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(k));
        ++dropped;
        dropped_one = true;
        break;
      }
      if (dropped_one) break;
    }
    if (!dropped_one) return dropped;
  }
}

}  // namespace dodge::plan
