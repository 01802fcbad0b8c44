#pragma once
// AWSTC, artificially weighted spanning tree coverage, after
//   W. Dong, S. Liu, Y. Ding, X. Sheng, X. Zhu, "An Artificially Weighted Spanning Tree Coverage
//   Algorithm for Decentralized Flying Robots", IEEE Transactions on Automation Science and
//   Engineering, 2020 (IEEE Xplore document 9017928, the paper's reference for AWSTC).
// Decentralized: robots grow their spanning trees one cell a round, in id order, each from the
// shared trees alone (as DODGE's rounds do), so every robot can replay the others' choices.
// A robot's step in a round:
//   - Candidates: free cells adjacent to its tree that no tree holds yet.
//   - Artificial weight of candidate c: w(c) = |c - g| - lambda * min(D(c), D_cap), with g the
//     centre of inertia (mean row and column) of the cells no tree holds, |.| the Euclidean
//     distance in cells, and D(c) the geodesic distance from c to the nearest cell of a partner's
//     tree: the tree grows toward the uncovered area's centre and away from its partners. The
//     smallest weight wins, ties to the lower cell id.
//   - A robot whose tree touches no uncovered cell while some remain grows along the shortest
//     path through covered cells to the nearest uncovered one: the path's cells are covered twice
//     (the overlap AWSTC reports).
// Balance: a robot grows only while its tree holds fewer than ceil(F / m) cells (and only then
// tunnels), unless every robot has reached that size and cells are still uncovered; then every
// robot with an uncovered cell beside its tree grows. Uncovered cells always border some tree,
// so the rounds end, when no free cell is left uncovered.
// The weights' exact form and the re-planner of the paper are not reproduced: the published
// description is the heuristic above, and lambda and D_cap are this implementation's choices
// (AwstcOptions).

#include <string_view>

#include "dodge/plan/planner.hpp"

namespace dodge::plan {

struct AwstcOptions {
  double partner_weight = 1.0;  // lambda: cells of distance from partners worth one cell toward g
  int partner_cap = 8;          // D_cap: beyond this many steps a partner no longer repels
};

class AwstcPlanner final : public Planner {
 public:
  // Throws dodge::UsageError naming the option when one is out of range.
  explicit AwstcPlanner(AwstcOptions options = {});

  std::string_view name() const override { return "awstc"; }

  // Subareas sorted ascending, together all free cells, each connected and holding its robot's
  // start; cells on tunnelling paths are held by more than one robot. Throws
  // dodge::PlanningError for an invalid problem (see validateProblem). Deterministic;
  // Problem::seed is not used.
  Partition plan(const Problem& problem) const override;

 private:
  AwstcOptions options_;
};

}  // namespace dodge::plan
