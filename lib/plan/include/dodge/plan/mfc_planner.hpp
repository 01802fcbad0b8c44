#pragma once
// MFC, multi-robot forest coverage:
//   X. Zheng, S. Jain, S. Koenig, D. Kempe, "Multi-Robot Forest Coverage", IEEE/RSJ IROS 2005,
//   IEEE Xplore document 1545323,
// which covers the cell graph with m trees, one rooted at each robot's start, by the rooted
// min-max tree cover of
//   G. Even, N. Garg, J. Koenemann, R. Ravi, A. Sinha, "Min-max tree covers of graphs",
//   Operations Research Letters 32, 2004, pp. 309-315.
// Centralized: one planner sees every start. For a bound B (cells):
//   1. Contract the roots into one and take its BFS tree: every cell hangs under the start it is
//      geodesically closest to (ties to the lower index), as a multi-source BFS finds it.
//   2. Cut the tree bottom-up: a non-start cell whose uncut subtree holds >= B cells is cut off
//      with that subtree as one component. A cut cell has at most three children (one grid
//      neighbour is its parent), each below B, so a component holds [B, 3B - 2] cells. What stays
//      under start i is robot i's residual tree.
//   3. Match components to robots, at most one each, a component to robot i only when some of its
//      cells is within B steps of start i (maximum bipartite matching, augmenting paths).
//   4. Robot i's tree is its residual, its component and the shortest path from its start to the
//      component. B is feasible when every component is matched.
// Even et al. binary-search the smallest feasible B (a 4-approximation in the edge-weighted form).
// Here every B from 1 to F is tried, which costs little at these sizes, and the feasible one
// whose largest tree is smallest is kept (ties to the smaller B): never worse than the binary
// search's answer. Path cells that another tree also holds are covered twice: the subareas may
// overlap (the metrics count it), as MFC's trees may.

#include <string_view>

#include "dodge/plan/planner.hpp"

namespace dodge::plan {

// What one run chose, besides the partition: for reports and tests.
struct MfcResult {
  Partition partition;
  int bound = 0;       // the B that gave the partition
  int components = 0;  // components cut at that B (each matched to one robot)
};

class MfcPlanner final : public Planner {
 public:
  std::string_view name() const override { return "mfc"; }

  // Subareas sorted ascending, together all free cells, each connected and holding its robot's
  // start; they may share the cells of connecting paths. Throws dodge::PlanningError for an
  // invalid problem (see validateProblem). Deterministic; Problem::seed is not used.
  Partition plan(const Problem& problem) const override;

  // plan() with the bound and the component count.
  MfcResult solve(const Problem& problem) const;
};

}  // namespace dodge::plan
