#pragma once
// Coarse to fine. The learned planner's cost grows with the cube of its node count (a global
// attention per decision, about one decision per node), so on large maps it plans on blocks of
// b x b cells instead of cells: a block is a node of the coarse grid, free when any of its cells
// is free, and a robot starts in the block holding its start cell. The blocks a robot chose are
// then projected onto their free cells; cells that obstacles inside a block cut off from the
// rest of the robot's subarea are handed to a subarea they touch, and the cell-level post-passes
// (post_pass.hpp) give the final sizes. Block size 1 is the cell-level planner itself.

#include <memory>
#include <span>
#include <vector>

#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::plan {

// The block size `auto` picks for a rows x cols grid and a team of `robots`: the smallest b whose
// coarse grid has at most max(kAutoBlockNodes, kAutoBlocksPerRobot * robots) nodes (obstacle
// blocks count: the policy attends over them too), so a large team still gets several blocks
// each.
inline constexpr int kAutoBlockNodes = 400;
inline constexpr int kAutoBlocksPerRobot = 10;
int autoBlockSize(int rows, int cols, int robots);

// The block size a plan uses: `requested`, or autoBlockSize when it is 0. Robots whose starts
// share a block start on the same coarse node and both hold it.
int chooseBlockSize(const map::CellGrid& grid, int robots, int requested);

class BlockGrid {
 public:
  // Throws std::invalid_argument when block < 1. Keeps a reference: `fine` must outlive it.
  BlockGrid(const map::CellGrid& fine, int block);

  int block() const { return block_; }
  const map::CellGrid& fine() const { return *fine_; }
  // ceil(rows / b) x ceil(cols / b); a block is blocked when all its cells are.
  const map::CellGrid& coarse() const { return *coarse_; }
  const std::shared_ptr<const map::CellGrid>& coarseShared() const { return coarse_; }
  map::CellId blockOf(map::CellId cell) const { return block_of_[static_cast<std::size_t>(cell)]; }
  std::vector<map::CellId> blocksOf(std::span<const map::CellId> cells) const;
  // The free cells of `block`, ascending.
  std::vector<map::CellId> freeCells(map::CellId block) const;

 private:
  const map::CellGrid* fine_;
  int block_;
  std::shared_ptr<const map::CellGrid> coarse_;
  std::vector<map::CellId> block_of_;  // per fine cell
};

struct Projection {
  Partition partition;  // on the fine grid: connected subareas holding their starts, all free cells covered
  int handed_over = 0;  // cells cut off from their owner's subarea (or in no chosen block) given to a neighbour
};

// Projects `coarse` (subareas of blocks, one per robot, each holding the block of the robot's
// start; overlaps allowed) onto the fine grid: each robot keeps the free cells of its blocks that
// are 4-connected to its start within them; every other free cell joins, breadth-first from the
// kept cells, the subarea of the cell it is first reached from (sources in ascending cell order,
// a shared source counted for its lowest robot). Cells of a block two robots chose (or started
// in) stay with both where both keep them: the trim pass decides. Deterministic. Throws PlanningError when a
// subarea does not hold its start's block or a free cell cannot be reached.
Projection projectBlocks(const BlockGrid& blocks, std::span<const map::CellId> starts, const Partition& coarse);

}  // namespace dodge::plan
