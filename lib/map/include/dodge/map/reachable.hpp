#pragma once
// The part of a map the robots can reach. Real occupancy grids (SLAM output) hold free pixels
// outside the walls, specks inside racks and closed rooms that no robot can drive to; planning
// them would fail (plan::validateProblem), so by default the commands plan the free cells
// reachable from the starts and report the rest with where it lies.

#include <span>
#include <vector>

#include "dodge/map/cell_grid.hpp"

namespace dodge::map {

// A 4-connected region of free cells, with its bounding box in cells (inclusive).
struct FreeRegion {
  int cells = 0;
  Cell first;  // the smallest row and column of its cells
  Cell last;   // the largest
};

struct ReachableArea {
  CellGrid grid;                       // the input grid with every free cell no start reaches blocked
  std::vector<CellId> unreachable;     // those cells, ascending
  std::vector<FreeRegion> regions;     // their regions, largest first (ties: top-left first)
};

// Throws std::invalid_argument for a start off the grid.
ReachableArea reachableArea(const CellGrid& grid, std::span<const CellId> starts);

// The grid with only its largest 4-connected free region free (ties: the region holding the
// lowest cell id), where random starts go so that all robots can reach one another.
CellGrid largestFreeRegion(const CellGrid& grid);

}  // namespace dodge::map
