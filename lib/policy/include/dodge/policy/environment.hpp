#pragma once
// The DODGE environment: the paper's sequential decision process (section III, Algorithm 1).
// Robots expand their subareas T_i round by round, each once a round (in id order, or the most
// hemmed-in first: EnvConfig::turn_order), each seeing every earlier choice. A robot's action
// is one of its candidate cells C_i^t (eq. 2) or the lazy-evaluation node, whose features are
// all zero. One environment serves training and deployment, so what was trained is what runs.
//
// Nodes V_s: every cell of the grid (obstacles included) plus the lazy node, index cells().
// Node features (x, y, w, o), agent-specific:
//   x, y  position relative to the agent's initial node g_i, divided by max(rows, cols)
//   w     artificial potential field, eq. (3): eta * sum_i 1 / (||(n, g_i)||_s + 1), eta scaling
//         the largest value to 1; 0 on obstacles (and everywhere when the APF is switched off)
//   o     multi-hot occupancy of length C_l + 1: slot id for each robot holding the cell, slot
//         C_l for an obstacle. A team larger than C_l (only where ids may exceed it,
//         EnvConfig::wide_teams): robot i sees itself and its C_l - 1 nearest robots (straight-line
//         distance between starts, ties to the lower index), in id order, in slots 0..C_l - 1, and
//         the cells of every other robot as obstacles.
// Candidates C_i^t: free cells not in T_i that are 4-adjacent to T_i. Cells other robots hold
// stay candidates: overlap is possible and penalised by the reward.
// Reward R_m = -(r_r + r_o), eq. (4): r_r free cells nobody holds, r_o = sum over pairs i < j of
// |T_i ∩ T_j| (plan::Metrics uses the same definition).

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::policy {

// Who acts next within a round. Every robot acts once a round either way.
enum class TurnOrder : std::uint8_t {
  kIds = 0,  // ascending id, as the paper's Algorithm 1
  // The robot yet to act this round with the fewest free candidates (cells nobody holds), ties
  // to the lower id; robots with none act after all others. A robot about to be enclosed claims
  // before its neighbours close it in: on 60 validation terrains at 20x20 the largest subarea
  // with 16 robots fell from 1.090 to 1.062 of the ideal with the same weights (README, "Turn
  // order").
  kFewestFreeFirst = 1,
};

struct EnvConfig {
  int max_robots = 20;          // C_l: occupancy slots, so robot ids must be in [0, C_l)
  bool use_apf = true;          // w feature on (ablation: off gives w = 0)
  int lookahead = 2;            // f of heuristic guidance, eq. (10)
  // When positive, f is instead the grid's longer side over this many cells, rounded (at least
  // 1): the best f measured grew with the map, 5 at 20x20 and 10 at 40x40 (README, "Heuristic
  // guidance over a share of the map").
  int lookahead_side = 0;
  // Training stops after the horizon N = ceil((coverable - initial cells) / m) rounds;
  // deployment stops at full coverage.
  bool training_horizon = false;
  // Robots may start on one node (a coarse grid's block holding two starts, plan/blocks.hpp):
  // each holds it from the start, and the shared node counts as overlap.
  bool shared_starts = false;
  // More robots than C_l, with any distinct ids: the slot rule above. Off: ids in [0, C_l).
  bool wide_teams = false;
  TurnOrder turn_order = TurnOrder::kIds;
};

// "ids" and "fewest-free", as the command line spells them; parseTurnOrder throws
// dodge::UsageError naming `field` for anything else.
const char* toString(TurnOrder order);
TurnOrder parseTurnOrder(const std::string& text, const std::string& field);

inline constexpr int kPositionFeatures = 3;  // x, y, w
inline int featureCount(const EnvConfig& c) { return kPositionFeatures + c.max_robots + 1; }
// f of eq. (10) for a grid of rows x cols under `c`.
int lookaheadFor(const EnvConfig& c, int rows, int cols);

class CoverageEnv {
 public:
  // starts[k] and ids[k] belong to robot k; robots act in config.turn_order. Throws
  // dodge::PlanningError when an id is outside [0, C_l) or repeated, or the problem is invalid
  // (plan::validateProblem).
  CoverageEnv(const map::CellGrid& grid, std::vector<map::CellId> starts, std::vector<int> ids, EnvConfig config);
  // The same, keeping `grid` alive for as long as the environment (and its copies) live.
  CoverageEnv(std::shared_ptr<const map::CellGrid> grid, std::vector<map::CellId> starts, std::vector<int> ids,
              EnvConfig config);

  const map::CellGrid& grid() const { return *grid_; }
  const EnvConfig& config() const { return config_; }
  int cells() const { return grid_->size(); }
  int nodes() const { return grid_->size() + 1; }
  int lazyNode() const { return grid_->size(); }
  int robots() const { return static_cast<int>(starts_.size()); }
  int featureDim() const { return featureCount(config_); }
  map::CellId start(int robot) const { return starts_[static_cast<std::size_t>(robot)]; }
  int id(int robot) const { return ids_[static_cast<std::size_t>(robot)]; }

  // The robot whose turn it is, its round (1-based, as t in Algorithm 1), and whether the
  // episode has ended.
  int currentRobot() const { return order_[static_cast<std::size_t>(turn_)]; }
  int round() const { return round_; }
  bool done() const { return done_; }
  // N, the training horizon in rounds.
  int horizon() const { return horizon_; }
  // f of eq. (10) on this grid (EnvConfig::lookahead_side).
  int lookahead() const { return config_.lookahead; }

  // Node features of robot `robot`'s observation, nodes() x featureDim() floats, row-major.
  void features(int robot, std::span<float> out) const;
  // Features of one node as robot `robot` sees it (featureDim() floats).
  void nodeFeatures(int robot, int node, std::span<float> out) const;
  // C_i^t in ascending cell order (the lazy node is not included: it is always allowed).
  void candidates(int robot, std::vector<int>& out) const;
  // P_n of heuristic guidance for candidate `cell`: free cells outside T_i reachable from it
  // within f steps through free cells outside T_i, the cell itself excluded.
  void potentialNodes(int robot, int cell, std::vector<int>& out) const;

  // Applies the current robot's action (a candidate cell or lazyNode()) and moves the turn on.
  // Throws std::invalid_argument for an action that is not allowed; the state is unchanged then.
  void step(int node);

  // Free candidates of `robot`: its candidates nobody holds.
  int freeCandidates(int robot) const;

  // Gives `robot` a cell it would have chosen earlier, outside the turn order: re-planning after
  // a robot's death rebuilds a replica from the choices kept (agent/replan.hpp). The cell must be
  // a candidate of the robot (free, not held by it, next to its cells), else
  // std::invalid_argument and the state is unchanged. Ends a deployment episode at full coverage.
  void claim(int robot, map::CellId cell);

  bool holds(int robot, map::CellId cell) const {
    return member_[static_cast<std::size_t>(robot) * static_cast<std::size_t>(cells()) + static_cast<std::size_t>(cell)] != 0;
  }
  int holders(map::CellId cell) const { return holders_[static_cast<std::size_t>(cell)]; }
  int uncovered() const { return uncovered_; }
  int overlap() const { return overlap_; }
  bool fullCoverage() const { return uncovered_ == 0; }
  // R_m of eq. (4); meaningful at any time, the trainer reads it at the end.
  double reward() const { return -static_cast<double>(uncovered_ + overlap_); }
  // Cells each robot chose in order (its start first).
  const std::vector<int>& chosen(int robot) const { return chosen_[static_cast<std::size_t>(robot)]; }
  // T as a partition (subareas sorted ascending).
  plan::Partition partition() const;

 private:
  bool isCandidate(int robot, int node) const;
  void assignSlots();
  void applyCell(int robot, map::CellId cell);
  void advanceTurn();
  void orderRestOfRound();

  std::shared_ptr<const map::CellGrid> owned_grid_;  // set by the owning constructor only
  const map::CellGrid* grid_;
  map::CellGraph graph_;
  EnvConfig config_;
  std::vector<map::CellId> starts_;
  std::vector<int> ids_;
  std::vector<int> order_;              // robot indices in this round's order; order_[turn_] acts next
  std::vector<float> apf_;              // w per cell
  std::vector<int> slot_;               // wide teams: slot_[r * m + k], robot k's slot as r sees it (-1: an obstacle)
  std::vector<std::uint8_t> member_;    // robots x cells
  std::vector<int> holders_;            // per cell
  std::vector<std::vector<int>> chosen_;
  int turn_ = 0;
  int round_ = 1;
  int horizon_ = 0;
  int uncovered_ = 0;
  int overlap_ = 0;
  bool done_ = false;
  mutable std::vector<int> bfs_depth_;  // scratch for potentialNodes, all -1 between calls
  mutable std::vector<int> bfs_queue_;
  mutable std::vector<unsigned> seen_;  // scratch for freeCandidates: cells marked with stamp_
  mutable unsigned stamp_ = 0;
  std::vector<int> order_key_;          // scratch for orderRestOfRound, per robot
};

}  // namespace dodge::policy
