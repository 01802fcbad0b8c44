#pragma once
// DARP, Divide Areas based on the Robots' initial Positions:
//   A. C. Kapoutsis, S. A. Chatzichristofis, E. B. Kosmatopoulos, "DARP: Divide Areas Algorithm
//   for Optimal Multi-Robot Coverage Path Planning", Journal of Intelligent & Robotic Systems 86,
//   2017, pp. 663-680, doi:10.1007/s10846-016-0461-x.
// The paper's iteration (its symbols below), with the update rules of the authors' public
// implementation (athakapo/DARP, Java; its Python port alice-st/DARP), whose names are quoted:
//   E_i^0(x)  distance of cell x from robot i's start. Here the geodesic BFS distance over the
//             free cells (map::CellGraph::distances), not the paper's Euclidean one, so a region
//             never reaches around a wall towards a start that is close but cut off.
//   E_i       = m_i * C_i (.) R (.) E_i^0, the evaluation matrix of robot i; C_i and R are
//             multiplied in again on every iteration (the implementation's FinalUpdateOnMetricMatrix).
//   A(x)      = argmin_i E_i(x), ties to the lowest index; a start cell always to its own robot.
//   k_i, f    cells assigned to i, fair share f = F / m (F free cells, m robots).
//   m_i       fair-share correction, multiplied in each iteration: correctionMult_i = 1 +
//             signum(-divFairError_i) * (plainError_i / totalNegPlainErrors) * (TotalNegPerc / 2),
//             with plainError_i = k_i / F and divFairError_i measured from the down/up thresholds
//             (downThres, upperThres): robots above the upper one grow E_i, robots below the lower
//             one shrink it, robots in between keep it (the Java implementation's rule).
//   C_i       connectivity correction for a robot whose cells are split: R_i the component
//             holding its start, Q_i its other cells; C_i = dist(x, R_i) / max - dist(x, Q_i) / max
//             scaled into [1 - cc, 1 + cc] (the implementation's CalcConnectedMultiplier over
//             NormalizedEuclideanDistanceBinary; here multi-source geodesic BFS distances).
//             C_i = 1 for a robot whose cells are connected.
//   R         random factors uniform in [1 - rl, 1 + rl], fresh each iteration, from dodge::Rng
//             seeded with Problem::seed.
// Goal: every region connected and |k_i - f| < t for all i. The threshold t starts at 1 (the
// rounding limit: every k_i is floor(f) or ceil(f)) and grows by one cell each time a round's
// iteration budget passes without success; the budget halves each time (the implementation raises
// termThr and halves MaxIter; DarpOptions::stall_iterations can end a round sooner). Each round starts again from E_i^0 and m_i = 1, as the Java
// implementation's rounds do, so a round that wandered into a bad state does not hand it on. An
// assignment met in any round counts: when t grows to above the imbalance of the most balanced
// connected assignment seen so far, that one is the answer. The very first assignment (geodesic
// distances alone) is connected, so there always is one, and the run ends by t = F.
// Iterations allocate nothing: all buffers are set up once.

#include <string_view>

#include "dodge/plan/planner.hpp"

namespace dodge::plan {

struct DarpOptions {
  // Iterations of the first round (t = 1) before t grows by one cell; halved each round, never
  // below 1, so a run takes at most about twice this many. The implementation's MaxIter is 80000;
  // on 49x49 terrains with 8, 14 and 20 robots (seeds 1-35) no run reached a goal state after
  // 19000 iterations of a round, so more mostly buys time. At least 1.
  int max_iterations = 20000;
  // When > 0, a round also ends after this many iterations in a row in which some region was
  // split. Not in the paper or the implementation; off by default. The runs that never balance
  // (about 1 in 8 with 20 robots above) spend their rounds that way, at about 3x the cost of an
  // iteration with connected regions, so 3000 makes them about 3x faster; but 2 of 35 runs with
  // 14 robots that recovered after 7700 and 12700 such iterations then ended one cell worse.
  int stall_iterations = 0;
  // cc: C_i spans [1 - cc, 1 + cc]; how hard one iteration pulls a split region together
  // (the implementation's CCvariation, 0.01). In (0, 1).
  double connectivity_variation = 0.01;
  // rl: the random factors span [1 - rl, 1 + rl]; they break ties and cycles between two
  // assignments (the implementation's randomLevel, 1e-4). In [0, 1).
  double random_level = 1e-4;
};

// What one run did, besides the partition: for reports, benchmarks and tests.
struct DarpResult {
  Partition partition;
  int iterations = 0;       // assignments evaluated, over all rounds
  int threshold_cells = 0;  // the t that was met: |k_i - f| < t for every robot (1: rounding limit)
};

class DarpPlanner final : public Planner {
 public:
  // Throws dodge::UsageError naming the option when one is out of range.
  explicit DarpPlanner(DarpOptions options = {});

  std::string_view name() const override { return "darp"; }

  // Subareas sorted ascending, pairwise disjoint, together all free cells, each connected and
  // holding its robot's start. Throws dodge::PlanningError for an invalid problem (see
  // validateProblem), naming the first free cell no start reaches where that is the fault.
  Partition plan(const Problem& problem) const override;

  // plan() with the iteration count and the threshold that was met.
  DarpResult solve(const Problem& problem) const;

  const DarpOptions& options() const { return options_; }

 private:
  DarpOptions options_;
};

}  // namespace dodge::plan
