#include "dodge/plan/blocks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {

int autoBlockSize(int rows, int cols, int robots) {
  const long long most = std::max<long long>(kAutoBlockNodes, static_cast<long long>(kAutoBlocksPerRobot) * robots);
  int b = 1;
  const auto nodes = [&](int s) { return static_cast<long long>((rows + s - 1) / s) * ((cols + s - 1) / s); };
  while (nodes(b) > most) ++b;
  return b;
}

int chooseBlockSize(const map::CellGrid& grid, int robots, int requested) {
  if (requested < 0) throw std::invalid_argument("chooseBlockSize: requested size " + std::to_string(requested) + " < 0");
  return requested == 0 ? autoBlockSize(grid.rows(), grid.cols(), robots) : requested;
}

BlockGrid::BlockGrid(const map::CellGrid& fine, int block) : fine_(&fine), block_(block) {
  if (block < 1) throw std::invalid_argument("BlockGrid: block size " + std::to_string(block) + " < 1");
  const int rows = (fine.rows() + block - 1) / block;
  const int cols = (fine.cols() + block - 1) / block;
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 1);
  block_of_.resize(static_cast<std::size_t>(fine.size()));
  for (map::CellId c = 0; c < fine.size(); ++c) {
    const map::Cell at = fine.cell(c);
    const map::CellId b = (at.row / block) * cols + at.col / block;
    block_of_[static_cast<std::size_t>(c)] = b;
    if (fine.isFree(c)) blocked[static_cast<std::size_t>(b)] = 0;
  }
  coarse_ = std::make_shared<const map::CellGrid>(rows, cols, std::move(blocked));
}

std::vector<map::CellId> BlockGrid::blocksOf(std::span<const map::CellId> cells) const {
  std::vector<map::CellId> out;
  out.reserve(cells.size());
  for (const map::CellId c : cells) out.push_back(blockOf(c));
  return out;
}

std::vector<map::CellId> BlockGrid::freeCells(map::CellId block) const {
  const map::Cell b = coarse_->cell(block);
  std::vector<map::CellId> out;
  for (int r = b.row * block_; r < std::min((b.row + 1) * block_, fine_->rows()); ++r) {
    for (int c = b.col * block_; c < std::min((b.col + 1) * block_, fine_->cols()); ++c) {
      const map::CellId id = fine_->id({r, c});
      if (fine_->isFree(id)) out.push_back(id);
    }
  }
  return out;
}

Projection projectBlocks(const BlockGrid& blocks, std::span<const map::CellId> starts, const Partition& coarse) {
  const map::CellGrid& grid = blocks.fine();
  const auto n = static_cast<std::size_t>(grid.size());
  const std::size_t m = starts.size();
  if (coarse.subareas.size() != m) {
    throw PlanningError("projectBlocks: " + std::to_string(coarse.subareas.size()) + " subareas for " + std::to_string(m) +
                        " robots");
  }
  const map::CellGraph graph(grid);
  Projection out;
  out.partition.subareas.resize(m);
  std::vector<int> owner(n, -1);  // lowest robot keeping the cell
  std::vector<std::uint8_t> chosen(n, 0);
  std::vector<map::CellId> queue;
  for (std::size_t k = 0; k < m; ++k) {
    const auto& mine = coarse.subareas[k].cells;
    if (!std::binary_search(mine.begin(), mine.end(), blocks.blockOf(starts[k]))) {
      throw PlanningError("projectBlocks: robot " + std::to_string(k) + "'s subarea does not hold the block of its start");
    }
    for (const map::CellId b : mine) {
      for (const map::CellId c : blocks.freeCells(b)) chosen[static_cast<std::size_t>(c)] = 1;
    }
    // The part of the chosen cells connected to the start.
    std::vector<map::CellId>& kept = out.partition.subareas[k].cells;
    kept.push_back(starts[k]);
    chosen[static_cast<std::size_t>(starts[k])] = 2;
    for (std::size_t head = 0; head < kept.size(); ++head) {
      for (const map::CellId nb : graph.neighbours(kept[head])) {
        if (nb == map::kNoCell || chosen[static_cast<std::size_t>(nb)] != 1) continue;
        chosen[static_cast<std::size_t>(nb)] = 2;
        kept.push_back(nb);
      }
    }
    std::fill(chosen.begin(), chosen.end(), std::uint8_t{0});
    std::sort(kept.begin(), kept.end());
    for (const map::CellId c : kept) {
      if (owner[static_cast<std::size_t>(c)] < 0) owner[static_cast<std::size_t>(c)] = static_cast<int>(k);
    }
  }
  // Breadth-first from every kept cell, in ascending order.
  for (map::CellId c = 0; c < grid.size(); ++c) {
    if (owner[static_cast<std::size_t>(c)] >= 0) queue.push_back(c);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int k = owner[static_cast<std::size_t>(queue[head])];
    for (const map::CellId nb : graph.neighbours(queue[head])) {
      if (nb == map::kNoCell || owner[static_cast<std::size_t>(nb)] >= 0) continue;
      owner[static_cast<std::size_t>(nb)] = k;
      out.partition.subareas[static_cast<std::size_t>(k)].cells.push_back(nb);
      queue.push_back(nb);
      ++out.handed_over;
    }
  }
  for (map::CellId c = 0; c < grid.size(); ++c) {
    if (grid.isFree(c) && owner[static_cast<std::size_t>(c)] < 0) {
      throw PlanningError("projectBlocks: free cell " + map::cellText(grid.cell(c)) + " cannot be reached from any start");
    }
  }
  for (auto& s : out.partition.subareas) std::sort(s.cells.begin(), s.cells.end());
  return out;
}

}  // namespace dodge::plan
