#pragma once
// DARP, Divide Areas based on the Robots' initial Positions:
//   A. C. Kapoutsis, S. A. Chatzichristofis, E. B. Kosmatopoulos, "DARP: Divide Areas Algorithm
//   for Optimal Multi-Robot Coverage Path Planning", Journal of Intelligent & Robotic Systems 86,
//   2017, pp. 663-680, doi:10.1007/s10846-016-0461-x.
// The paper's iteration (its symbols below), with the update rules of the authors' public
// implementations (athakapo/DARP, Java; alice-st/DARP, Python, "the reference"), whose names are
// quoted:
//   E_i^0(x)  distance of cell x from robot i's start: Euclidean, as the paper and both
//             implementations (DarpOptions::start_distance; geodesic BFS steps optional).
//   E_i       = m_i * C_i (.) R (.) E_i^0, the evaluation matrix of robot i; C_i and R are
//             multiplied in again on every iteration (the implementation's FinalUpdateOnMetricMatrix).
//   A(x)      = argmin_i E_i(x), ties to the lowest index; a start cell always to its own robot.
//   k_i, f    cells assigned to i, fair share f = F / m (F free cells, m robots).
//   m_i       fair-share correction, multiplied in each iteration: correctionMult_i = 1 +
//             signum(-divFairError_i) * (plainError_i / totalNegPlainErrors) * (TotalNegPerc / 2),
//             with plainError_i = k_i / F and divFairError_i measured from the down/up thresholds
//             (downThres, upperThres): robots above the upper one grow E_i, every other robot
//             shrinks it (the Python rule; the Java one keeps E_i of robots within the band:
//             DarpOptions::shrink_in_band).
//   C_i       connectivity correction for a robot whose cells are split: R_i the component
//             holding its start, Q_i its other cells; C_i = dist(x, R_i) / max - dist(x, Q_i) / max
//             over every tile of the grid, scaled into [1 - cc, 1 + cc] (CalcConnectedMultiplier
//             over NormalizedEuclideanDistanceBinary: exact Euclidean distance transforms).
//             C_i = 1 for a robot whose cells are connected.
//   R         random factors uniform in [1 - rl, 1 + rl], fresh each iteration, from dodge::Rng
//             seeded with Problem::seed.
// Goal: every region connected and |k_i - f| < t for all i. The threshold t starts at 1 (the
// rounding limit: every k_i is floor(f) or ceil(f)) and grows by one cell each time a round's
// iteration budget passes without success; the budget halves each time (both implementations
// raise termThr and halve MaxIter). The matrices carry on from round to round, as the Python
// implementation's do (the Java one starts each round again from E_i^0: restart_rounds). An
// assignment met in any round counts: when t grows to above the imbalance of the most balanced
// connected assignment seen so far, that one is the answer. Where no iteration had every region
// connected, the geodesic variant's answer is returned (DarpResult::geodesic_fallback): its first
// assignment is connected, so there always is one.
// Why Euclidean: with geodesic distances for C_i our DARP stopped above the rounding limit on
// about 1 in 9 49x49 terrains with 20 robots where the reference converged (README, "DARP").
// Iterations allocate nothing: all buffers are set up once.

#include <string_view>

#include "dodge/plan/planner.hpp"

namespace dodge::plan {

// Distances for E_i^0 and for the connectivity correction C_i.
enum class DarpDistance {
  kGeodesic,   // BFS steps over the free cells
  kEuclidean,  // straight-line, through obstacles (the paper and the reference implementation)
};

struct DarpOptions {
  // Iterations of the first round (t = 1) before t grows by one cell; halved each round, never
  // below 1, so a run takes at most about twice this many. 0: automatic, the reference's MaxIter
  // of 80000 where an iteration is cheap and less on large maps, so a run that never converges
  // still ends in about a minute: 6e8 / (F * m) clamped to [20000, 80000] (80000 at 20x20 with up
  // to 20 robots, 20000 at 49x49 with 14 or 20). Converged runs needed up to 73,110 iterations at
  // 20x20 and 9,826 at 49x49 with 20 robots (README, "DARP"). Otherwise at least 1.
  int max_iterations = 0;
  // Iterations over all rounds (the fallback's apart) before the run ends with the most balanced
  // connected assignment it has met, whatever the threshold (DarpResult::budget_spent). 0:
  // automatic, 6e9 / (F * m): 139k at 49x49 with 20 robots, which no run there reaches (rounds
  // halve: at most about twice max_iterations), 20k at 128x128 and 5k at 256x256 with 20 robots,
  // 1k at 256x256 with 100. Measured on one core: at most 39 s at 128x128 and 105-203 s at
  // 256x256 with 20 robots (README, "The learned planner at scale"). Deterministic: a count, not
  // a clock. Otherwise at least 1.
  int total_iterations = 0;
  // When > 0, a round also ends after this many iterations in a row in which some region was
  // split. Not in the paper or the implementation; off by default. Measured with geodesic
  // distances, before issue 19: the runs that never balanced (about 1 in 8 with 20 robots on
  // 49x49) spent their rounds that way, at about 3x the cost of an
  // iteration with connected regions, so 3000 makes them about 3x faster; but 2 of 35 runs with
  // 14 robots that recovered after 7700 and 12700 such iterations then ended one cell worse.
  int stall_iterations = 0;
  // cc: C_i spans [1 - cc, 1 + cc]; how hard one iteration pulls a split region together
  // (the implementation's CCvariation, 0.01). In (0, 1).
  double connectivity_variation = 0.01;
  // rl: the random factors span [1 - rl, 1 + rl]; they break ties and cycles between two
  // assignments (the implementation's randomLevel, 1e-4). In [0, 1).
  double random_level = 1e-4;
  DarpDistance start_distance = DarpDistance::kEuclidean;         // E_i^0
  DarpDistance connectivity_distance = DarpDistance::kEuclidean;  // C_i
  // Robots within the band of the fair share shrink E_i too (the Python implementation: every
  // robot not above upperThres gets 1 - step); false: they keep it (the Java implementation).
  // On the 100 49x49 terrains keeping missed the rounding limit on one more terrain with 14
  // robots and one more with 20.
  bool shrink_in_band = true;
  // Each round starts again from E_i^0 (Java); false: the matrices carry on (Python). Starting
  // again, Euclidean runs on some 20x20 terrains never again met a connected assignment.
  bool restart_rounds = false;
  // The Python implementation's goal and thresholds: counts without the start cells, termThr
  // from 0 when (F - m) divides by m, |k - f| <= termThr, downThres and upperThres over all
  // rows x cols tiles. false: counts with the starts, |k_i - f| < t from t = 1, thresholds over F.
  bool reference_goal = false;
  // When > 0, the rounds stop after this threshold (Python's dcells, 2) and the most balanced
  // connected assignment seen is the answer; 0: the threshold grows until one is met.
  int last_threshold = 0;
  // The answer then goes through the learned planner's balance pass (balanceSubareas, balance.hpp),
  // which moves border cells and pieces between neighbouring subareas while each stays connected:
  // DARP's iteration often ends a cell or two above the rounding limit on small subareas (20x20
  // with 16 or 20 robots), where exact sizes are hard to hit. Not in the paper or the
  // implementations (the "reference" and "geodesic" variants leave it off); DarpResult keeps the
  // iteration's own largest subarea; `dodge plan --darp-own` and `dodge bench`'s darp:own rows give
  // DARP's own assignment.
  bool balance = true;
  // With balance: every this many iterations, the most balanced connected assignment met since
  // the last check goes through the pass (the best result is kept), and the run ends as soon as a
  // result reaches what no plan can beat: ceil(F / m) cells, or the passage bound
  // (bottleneck.hpp) where that binds. The iteration has then done its part: on floors with walls
  // it may never converge by itself, while the pass finishes what it met early. At least 1.
  int balance_check = 1000;
  // With balance: the run also ends at a check this many iterations after the kept result's
  // largest subarea last fell. On terrains (20 each at 20x20 with 4-20 robots and 49x49 with
  // 8-20) the longest such wait that still ended in a fall was 33,000 iterations (20x20 with 20
  // robots); on the depot floor of configs/maps 35,000. At least 1.
  int balance_patience = 40000;
  // With balance: when no iteration has had every region connected after this many, the run goes
  // on with the geodesic variant at once (its first assignment is connected), not after the
  // whole budget as DARP's own does: on floors with walls between rooms that are near in a
  // straight line, Euclidean regions may never all connect. On those terrains the first
  // connected assignment came after at most 5,687 iterations (20x20 with 18 robots). At least 1.
  int connect_patience = 8000;
};

// The options of a named variant: "dodge" (DarpOptions{}), "reference" (the authors' Python
// implementation: Euclidean distances, every robot not above the band shrinks, rounds carry on,
// its goal and thresholds, 80000 iterations, dcells = 2) or "geodesic" (this project's DARP
// before it used Euclidean distances); neither has a budget over all rounds or the balance pass. Throws dodge::UsageError naming `field` for another name.
DarpOptions darpVariant(std::string_view name, std::string_view field);

// What one run did, besides the partition: for reports, benchmarks and tests.
struct DarpResult {
  Partition partition;
  int iterations = 0;       // assignments evaluated, over all rounds
  // The t that was met: |k_i - f| < t for every robot (1: rounding limit); where the balance checks
  // end the run, that of the most balanced connected assignment the iteration had met.
  int threshold_cells = 0;
  bool connected = true;    // false only inside the solver: no iteration had every region connected
  // No iteration of the chosen variant had every region connected (Euclidean distances can keep
  // a region split across a wall), so the answer is the geodesic variant's.
  bool geodesic_fallback = false;
  int fallback_after = 0;  // with geodesic_fallback: the iterations before the geodesic variant took over
  // The run reached total_iterations: the answer is the most balanced connected assignment met
  // (threshold_cells says how far from the rounding limit), not one the rounds converged to.
  bool budget_spent = false;
  int iteration_budget = 0;  // the total_iterations that applied
  // With DarpOptions::balance: the largest subarea of the iteration's assignment that the answer
  // was balanced from (cells), and how many cells the balance pass moved on it (0 without it).
  int own_largest = 0;
  int balance_moves = 0;
  int balance_runs = 0;            // assignments that went through the pass
  bool balance_ended = false;      // a check ended the run: at the target, or balance_patience
  bool balance_at_target = false;  // the answer is at ceil(F / m) or the passage bound: optimal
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
