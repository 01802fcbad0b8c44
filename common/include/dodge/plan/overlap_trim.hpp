#pragma once
// A cell that several subareas hold needs one sweep, not several. Learned and tree-growing
// planners can claim a cell twice (DODGE's candidates, eq. (2), include other robots' cells);
// this pass keeps such a cell in one holder and drops it from the others wherever dropping it
// leaves the subarea 4-connected and keeps the robot's start, so every STC route still exists
// and every free cell stays covered. The largest subarea sheds first: the overlap goes and the
// longest route gets shorter, never longer. Deterministic (ties: lower robot index, then lower
// cell id), so every robot that runs it on the same plan gets the same subareas.

#include <span>

#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::plan {

// Trims `partition` in place (subareas stay sorted ascending); returns how many (robot, cell)
// memberships it dropped. Each subarea must be 4-connected and hold starts[k]; a cell shared
// only through cut cells of every holder stays shared.
int trimOverlaps(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition);

}  // namespace dodge::plan
