#include "dodge/plan/metrics.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace dodge::plan {

Metrics computeMetrics(const map::CellGrid& grid, const Partition& partition) {
  Metrics m;
  m.robots = static_cast<int>(partition.subareas.size());
  m.coverable_cells = grid.freeCount();
  // holders[c]: how many subareas hold cell c; a cell held by h robots adds h(h-1)/2 pairs.
  std::vector<int> holders(static_cast<std::size_t>(grid.size()), 0);
  m.max = 0;
  m.min = std::numeric_limits<int>::max();
  for (std::size_t k = 0; k < partition.subareas.size(); ++k) {
    const auto& cells = partition.subareas[k].cells;
    for (map::CellId c : cells) {
      if (c < 0 || c >= grid.size() || grid.blocked(c)) {
        throw std::invalid_argument("computeMetrics: robot " + std::to_string(k) + " holds cell " +
                                    std::to_string(c) + ", which is " + (c < 0 || c >= grid.size() ? "off the grid" : "blocked"));
      }
      ++holders[static_cast<std::size_t>(c)];
    }
    const int length = 4 * static_cast<int>(cells.size());  // an STC route has 4 mini-cells per cell
    m.max = std::max(m.max, length);
    m.min = std::min(m.min, length);
  }
  if (partition.subareas.empty()) m.min = 0;
  for (map::CellId c = 0; c < grid.size(); ++c) {
    const int h = holders[static_cast<std::size_t>(c)];
    if (grid.isFree(c) && h == 0) ++m.uncovered_cells;
    m.overlap_cells += h * (h - 1) / 2;
  }
  m.full_coverage = m.uncovered_cells == 0;
  m.ideal_max = m.robots > 0 ? 4.0 * m.coverable_cells / m.robots : 0.0;
  m.ratio = m.ideal_max > 0.0 ? m.max / m.ideal_max : 0.0;
  m.overlap_rate = m.coverable_cells > 0 ? static_cast<double>(m.overlap_cells) / m.coverable_cells : 0.0;
  return m;
}

}  // namespace dodge::plan
