#pragma once
// The partition stage of the pipeline: split the free cells among robots. A planner gets the
// grid and each robot's start cell and returns one subarea per robot. Subareas may overlap
// (a learned or decentralized planner can claim a cell twice); the metrics count that.
// A new planner is one new file behind this interface plus one registration (registry.hpp).

#include <cstdint>
#include <string_view>
#include <vector>

#include "dodge/map/cell_grid.hpp"

namespace dodge::plan {

// What every planner is asked to solve.
struct Problem {
  const map::CellGrid* grid = nullptr;  // must outlive the call
  std::vector<map::CellId> starts;      // starts[k] is robot k's start cell, all distinct and free
  std::uint64_t seed = 1;               // for planners that draw random numbers (same seed, same plan)
};

// T_i of the paper: the cells robot i must cover, sorted ascending, no duplicates.
struct Subarea {
  std::vector<map::CellId> cells;
  bool operator==(const Subarea&) const = default;
};

// T = {T_1, ..., T_m}: subareas[k] belongs to robot k.
struct Partition {
  std::vector<Subarea> subareas;
  bool operator==(const Partition&) const = default;
};

class Planner {
 public:
  virtual ~Planner() = default;

  // Short name used on the command line and in reports ("voronoi", "darp").
  virtual std::string_view name() const = 0;

  // Partitions the free cells. Throws dodge::PlanningError when the problem cannot be solved
  // (e.g. a start that is blocked, or free cells no robot can reach). Deterministic for a
  // given problem, seed included.
  virtual Partition plan(const Problem& problem) const = 0;
};

// Checks what every planner relies on: a grid, at least one robot, starts on free cells inside
// the grid, no two robots on one cell, every free cell reachable from some start.
// Throws dodge::PlanningError naming the first violation.
void validateProblem(const Problem& problem);

}  // namespace dodge::plan
