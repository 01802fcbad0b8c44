#pragma once
// Spanning Tree Coverage: Y. Gabriely and E. Rimon, "Spanning-tree based coverage of continuous
// areas by a mobile robot", Annals of Mathematics and Artificial Intelligence 31, 2001.
// A spanning tree over a connected subarea's cells, then the circumnavigation of that tree on
// mini-cells: every mini-cell of the subarea exactly once, each step a 4-neighbour move, and the
// last mini-cell next to the first, so the route is a closed tour of length 4 x cells.

#include <span>
#include <vector>

#include "dodge/map/cell_grid.hpp"

namespace dodge::route {

struct Route {
  std::vector<map::MiniCell> waypoints;  // in driving order, starting in the start cell
  int turns = 0;                         // changes of heading along the closed tour
};

struct StcOptions {
  // Several tree shapes are tried and the route with the fewest turns is kept (ties: the first).
  // In order: rows first then vertical connectors (ascending scan), columns first then horizontal
  // connectors (ascending), the same two with descending scans, a depth-first tree from the
  // start, then rows-first / columns-first trees with seeded random connector orders. At least 1.
  int tree_shapes = 6;
};

// An edge of a spanning tree: two 4-adjacent cells of the subarea.
struct CellEdge {
  map::CellId a = 0;
  map::CellId b = 0;
};

// Builds the route for a connected subarea (cell ids of `grid`, any order) from `start`, a cell
// of the subarea. The route begins at the start cell's top-left mini-cell. The result depends on
// the set of cells, not on their order in `subarea`.
// Throws std::invalid_argument when the subarea is empty, not connected, holds blocked cells,
// cells outside the grid or the same cell twice, when it does not contain `start`, or when
// options.tree_shapes < 1.
Route buildStcRoute(const map::CellGrid& grid, std::span<const map::CellId> subarea, map::CellId start,
                    const StcOptions& options = {});

// Circumnavigates a given spanning tree of the subarea (the second half of STC, section III of
// the paper), from the start cell's top-left mini-cell. For tests and for callers that build
// their own trees.
// Throws std::invalid_argument for a bad subarea or start (as buildStcRoute), and when `tree`
// is not a spanning tree of it: an edge leaves the subarea or joins cells that are not
// 4-neighbours, an edge closes a cycle, or there are not cells - 1 edges.
Route circumnavigateTree(const map::CellGrid& grid, std::span<const map::CellId> subarea,
                         std::span<const CellEdge> tree, map::CellId start);

// Counts heading changes along a closed tour of mini-cells (wrapping from last to first). The
// heading of a step is the sign of its row and column change.
int countTurns(std::span<const map::MiniCell> tour);

}  // namespace dodge::route
