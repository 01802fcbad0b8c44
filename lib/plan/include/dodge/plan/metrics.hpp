#pragma once
// Plan quality, as defined in the paper (section VI-B, Table I). Route lengths are in
// mini-cells: an STC route over a subarea of k cells has 4k steps. One definition, used by the
// CLI, the benchmarks and the learned planner's reward:
//   ideal_max    = coverable mini-cells / robots
//   max, min     = longest and shortest route (4 |T_i|)
//   ratio        = max / ideal_max
//   overlap      = r_o of eq. (4): sum over robot pairs i < j of |T_i ∩ T_j|, in cells
//   overlap_rate = overlap / coverable cells
//   uncovered    = r_r of eq. (4): free cells in no subarea
//   full_coverage = uncovered == 0

#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::plan {

struct Metrics {
  int robots = 0;
  int coverable_cells = 0;
  double ideal_max = 0.0;
  int max = 0;
  int min = 0;
  double ratio = 0.0;
  int overlap_cells = 0;
  double overlap_rate = 0.0;
  int uncovered_cells = 0;
  bool full_coverage = false;
  double plan_seconds = 0.0;  // filled by whoever timed the planner
};

// Throws std::invalid_argument when a subarea holds a cell outside the grid or a blocked cell.
Metrics computeMetrics(const map::CellGrid& grid, const Partition& partition);

}  // namespace dodge::plan
