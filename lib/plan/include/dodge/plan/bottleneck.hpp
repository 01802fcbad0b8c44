#pragma once
// What the map's narrow passages force on every plan. Remove a cut C of k free cells (k = 1 to 3)
// that splits the free cells, and take some of the parts it leaves, P, with s robots' starts in
// them: a robot that holds a cell of P or C, inside a connected subarea, either starts in P or
// reaches it through C and holds a cell of C; C's cells belong to one robot each when no cell is
// shared. So at most s + k robots hold the |P| + k cells of P and C, and one of them holds at
// least ceil((|P| + k) / (s + k)). No planner can bring the longest subarea below that, whatever
// the rounding limit ceil(F/m) says: on a floor with 1 m cells behind narrow doors this, not the
// planner, is what keeps a ratio above the limit. With k = 1 and s = 0 it is the cells that hang
// off the map through one cell: one robot holds them all.

#include <span>
#include <vector>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/cell_grid.hpp"

namespace dodge::plan {

// Cuts of two cells are searched (a depth-first search per cell) on maps of at most
// kPairCutCells reachable free cells (a 49x49 terrain, not 128x128), cuts of three (one per pair
// of cells two steps apart) on maps of at most kTripleCutCells (the floors of configs/maps, 30x30
// terrains; about 0.5 s at 49x49).
inline constexpr int kPairCutCells = 5000;
inline constexpr int kTripleCutCells = 1500;

struct BottleneckBound {
  int cells = 0;   // no partition into connected subareas without shared cells has a largest
                   // subarea smaller than this: max(ceil(F / m), the best cut's bound)
  int behind = 0;  // cells of P behind the passage that binds (0: no passage binds)
  int behind_starts = 0;                // s: robots' starts among them
  std::vector<map::CellId> passage;     // the cut's cells, none when only ceil(F / m) binds
  double ratio() const;                 // cells / (F / m): the best ratio any such plan can have
  int free_cells = 0;                   // F: free cells the starts reach
  int robots = 0;
};

// Over the free cells reachable from `starts` (distinct free cells, at least one). One-cell
// cuts: linear in the cells (an iterative depth-first search, Tarjan's low links). Up to
// kPairCutCells cells, also two-cell cuts whose first cell alone does not split the map (one
// such search per cell), and up to kTripleCutCells three-cell cuts whose first two lie within
// two steps and split nothing alone or together (one per such pair). Throws std::invalid_argument for no start or a
// start off the grid or blocked.
BottleneckBound bottleneckBound(const map::CellGrid& grid, std::span<const map::CellId> starts);

}  // namespace dodge::plan
