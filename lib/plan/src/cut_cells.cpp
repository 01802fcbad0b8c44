#include "cut_cells.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dodge::plan::detail {

void checkPostPassInput(const char* pass, const map::CellGrid& grid, std::span<const map::CellId> starts,
                        const Partition& partition) {
  if (starts.size() != partition.subareas.size()) {
    throw std::invalid_argument(std::string(pass) + ": " + std::to_string(starts.size()) + " starts for " +
                                std::to_string(partition.subareas.size()) + " subareas");
  }
  for (const Subarea& s : partition.subareas) {
    for (const map::CellId c : s.cells) {
      if (c < 0 || c >= grid.size()) throw std::invalid_argument(std::string(pass) + ": cell " + std::to_string(c) + " is off the grid");
    }
  }
}

void CutCells::find(const std::vector<map::CellId>& cells, map::CellId start) {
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

void CutCells::walk(const std::vector<map::CellId>& cells, int root) {
  int time = 0;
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
  // A reached cell other than the root is a cut when some child's subtree cannot climb above it;
  // the root is one when it has two children or more.
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (disc_[k] >= 0) cut_[k] = 0;
  }
  int root_children = 0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int p = parent_[k];
    if (p == root) ++root_children;
    if (p < 0 || p == root) continue;
    if (low_[k] >= disc_[static_cast<std::size_t>(p)]) cut_[static_cast<std::size_t>(p)] = 1;
  }
  cut_[static_cast<std::size_t>(root)] = root_children > 1 ? 1 : 0;
}

}  // namespace dodge::plan::detail
