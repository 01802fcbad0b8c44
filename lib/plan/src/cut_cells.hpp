#pragma once
// What the post-passes that move cells between subareas (overlap_trim.cpp, balance.cpp) share:
// the check of their input, and the cut cells (articulation points) of the 4-connected subgraph
// induced by one subarea, the cells a subarea cannot lose without falling apart.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "dodge/map/cell_graph.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::plan::detail {

// Throws std::invalid_argument, naming `pass`, when the starts and subareas differ in number or a
// subarea holds a cell off the grid.
void checkPostPassInput(const char* pass, const map::CellGrid& grid, std::span<const map::CellId> starts,
                        const Partition& partition);

// Tarjan's low-link DFS from the robot's start, iterative so large subareas cannot overflow the
// stack. Cells the DFS does not reach are reported as cuts: they are never removed. Scratch is
// kept between calls, so repeated calls do not allocate once grown.
class CutCells {
 public:
  explicit CutCells(const map::CellGraph& graph) : graph_(graph), local_(static_cast<std::size_t>(graph.size()), -1) {}

  // Afterwards cut(k) says whether cells[k] is a cut cell.
  void find(const std::vector<map::CellId>& cells, map::CellId start);

  bool cut(std::size_t k) const { return cut_[k] != 0; }

 private:
  void walk(const std::vector<map::CellId>& cells, int root);

  const map::CellGraph& graph_;
  std::vector<int> local_;  // grid cell -> index in the subarea, -1 outside
  std::vector<int> disc_, low_, parent_;
  std::vector<std::uint8_t> cut_;
  std::vector<std::pair<int, int>> stack_;  // (cell index, next neighbour direction)
};

}  // namespace dodge::plan::detail
