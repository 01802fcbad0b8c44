#pragma once
// What the map's one-cell passages force on every plan. Free cells that hang off the rest of
// the map through a single cell v (a cut cell of the free-cell graph) and hold no robot's start
// can be reached, inside a connected subarea, only through v; v belongs to one robot when no
// cell is shared, so that robot holds all of them and v. No planner can then bring the longest
// subarea below that many cells, whatever the rounding limit ceil(F/m) says: on a floor with
// 1 m cells behind narrow doors this, not the planner, is what keeps a ratio above the limit.

#include <span>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/cell_grid.hpp"

namespace dodge::plan {

struct BottleneckBound {
  int cells = 0;   // no partition into connected subareas without shared cells has a largest
                   // subarea smaller than this: max(ceil(F / m), behind + 1)
  int behind = 0;  // start-free cells behind the passage (0: no passage binds)
  map::CellId passage = map::kNoCell;  // the cut cell, kNoCell when only ceil(F / m) binds
  double ratio() const;                // cells / (F / m): the best ratio any such plan can have
  int free_cells = 0;                  // F: free cells the starts reach
  int robots = 0;
};

// Over the free cells reachable from `starts` (distinct free cells, at least one). Linear in
// the cells (one iterative depth-first search, Tarjan's low links). Throws std::invalid_argument
// for no start or a start off the grid or blocked.
BottleneckBound bottleneckBound(const map::CellGrid& grid, std::span<const map::CellId> starts);

}  // namespace dodge::plan
