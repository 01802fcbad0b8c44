#pragma once
// Re-planning after a robot's death (the paper's failure re-planner, section VI-D), and the
// agreement that makes every robot re-plan from the same inputs.
//
// Epochs. Epoch 0 is the mission's plan. Every later epoch is decided by one ReplanCommit and
// planned with the same rounds as epoch 0 (protocol.hpp) by its participants only; robots that
// do not take part keep driving their routes.
//
// Detection (failure_detector.hpp). A peer is dead when no heartbeat came for timing.dead_after_ms, when it
// announces that it leaves (SIGTERM), or when it shows up with another incarnation after planning
// began (a restarted process has lost its state). Dead stays dead for the mission: a dead
// robot's later messages are ignored, and a robot that finds itself in a dead set (a slow robot
// declared dead, or a restarted one reading the commit history) takes no cells and stops.
//
// Agreement, in three steps (steps 1 and 2: replan_coordinator.hpp; step 3: FleetLedger); D is
// a robot's dead set, which only grows:
//  1. Ack. A robot whose D grows (its own detection, or a dead set in any ack or commit it
//     receives: sets are merged) stops driving and publishes ReplanAck for epoch E + 1 (E = the
//     latest committed epoch) with D and its cut: where it stopped on its route, whether it had
//     finished planning epoch E, and how many of epoch E's turns it had applied. It acks again
//     whenever D grows.
//  2. Commit. The coordinator is the lowest-id robot not in D. When every robot not in D has
//     acked epoch E + 1 with exactly its D, it publishes ReplanCommit: D, the participants, the
//     kind, the cuts and each dead robot's last known progress. If the coordinator dies, the
//     next lowest robot becomes coordinator once it has declared it dead; a second death before
//     the commit grows D and restarts step 1 for the same epoch; one after the commit starts
//     epoch E + 2. Robots resume driving (non-participants) or re-plan (participants) on the
//     commit; the pause between ack and commit is about one heartbeat period plus a round trip.
//  3. Re-plan, from the commit alone and the ledger every robot keeps identically (FleetLedger:
//     each robot's subarea and route, and the cells known covered):
//     - execution kind (every ack said epoch E's planning was complete): the cells already
//       covered by the participants (their route prefixes up to their cuts) and by the dead
//       robots (up to their last known progress) are ignored; the dead robots' uncovered cells
//       and the participants' uncovered cells are freed; cells of robots not taking part stay
//       theirs. The participants re-plan the freed cells with the policy from their current
//       cells and get new STC routes. Participants: every survivor, or only the dead robots'
//       neighbours (robots whose subareas touch a dead robot's), as the mission says.
//     - planning kind (some robot had not finished planning epoch E, e.g. a death during
//       planning): epoch E's survivors go on with its first keep_turns turns (the fewest any
//       survivor had applied, so every replica holds them), the dead robots' choices dropped:
//       their cells that nobody else holds are free again, and planning continues until full
//       coverage. Dead robots that were driving add their uncovered cells.
//     Freed cells that no participant can reach through freed cells are joined to one by the
//     shortest path through other free cells; those cells are covered twice.
//
// Conflicts. Two commits for one epoch can only come from two coordinators that could not hear
// each other (the lower one falsely suspected by the higher, or the two sides of a partition);
// the commit with the smaller dead set wins (then the lower coordinator id), and a robot that had
// followed the other switches to it.
//
// Partitions. Each commit names its parent (commitDigest of the commit of the epoch before; 0
// for epoch 1), so commits form a tree and every robot, and the monitor, follows the same
// branch: from the root, the winning child at each epoch. A robot applies a commit only when its
// parent is the last commit it applied; one on a branch it does not follow is held, and never
// stops it. When a cut-off robot or a split fleet hears the others again, the sides compare
// their commits for the epoch where they diverged: the winning side ignores the loser's commits
// (even those that name it dead) and goes on; a robot of the losing side, which the winner's
// commit names dead, stops for good (exit 4). Nothing is lost: the winner re-planned the losing
// side's uncovered cells as of its last progress; what the losing side drove meanwhile is driven
// again (the monitor reports it as double coverage). A robot that hears a winning sibling only
// after it applied a later epoch of its own branch, and is not in the winner's dead set, keeps
// its branch (it logs it): it never stops unless a winning commit names it. A robot that was not
// running itself (stopped, starved of CPU) gives its peers a fresh timeout before judging them silent,
// so that it does not declare the whole fleet dead on stale news. A falsely suspected
// robot that comes back stops as soon as it reads a dead set holding it. What it covered after
// its last progress reached the others is covered again by the participants (double coverage),
// and what it had not covered is in the re-plan: no cell is left uncovered.

#include <cstdint>
#include <memory>
#include <vector>

#include "dodge/agent/messages.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/blocks.hpp"
#include "dodge/plan/post_pass.hpp"
#include "dodge/policy/environment.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::agent {

// What one epoch plans: the cells to cover (the free cells of `grid`; the rest of the map is
// blocked in it), the participants and where they start, and the cells each participant holds
// already (planning kind: the choices kept).
// With a block size above 1 the policy plans on `blocks` (plan/blocks.hpp): the replica, the
// choices on the wire and the claims are in blocks, the grid and the starts in cells.
struct EpochProblem {
  std::uint32_t epoch = 0;
  std::shared_ptr<const map::CellGrid> grid;
  std::vector<int> ids;                           // ascending
  std::vector<map::CellId> starts;                // starts[k] belongs to ids[k]
  std::vector<std::vector<map::CellId>> claims;   // claims[k]: nodes held besides the start, in order
  int block = 1;                                  // config::blockSize of the mission
  std::shared_ptr<const plan::BlockGrid> blocks;  // of `grid`, when block > 1
};

// The first epoch: the mission's grid, robots and starts, its block size.
EpochProblem missionProblem(const config::Mission& mission);

// Sets problem.block and builds problem.blocks over problem.grid.
void setBlocks(EpochProblem& problem, int block);

// The replica an epoch's planning starts from (claims not applied): the grid or its blocks, the
// starts or their blocks, `config` in deployment mode.
policy::CoverageEnv epochReplica(const EpochProblem& problem, policy::EnvConfig config);

// The epoch's plan from its finished replica: the replica's subareas, projected onto cells when
// it planned on blocks, then the mission's post-passes.
plan::Partition epochPartition(const EpochProblem& problem, const policy::CoverageEnv& replica, const plan::PostPass& pass);

// Every robot's assignment as far as the fleet has agreed: identical on every robot, because it
// changes only when an epoch's planning ends (same replica everywhere) and on a commit.
class FleetLedger {
 public:
  explicit FleetLedger(const config::Mission& mission);

  struct Assignment {
    std::uint32_t epoch = 0;             // the epoch that gave it
    std::vector<map::CellId> subarea;    // ascending; empty before the first plan and once dead and re-planned
    route::Route route;                  // its STC route through `subarea`, built once here
  };
  int robots() const { return static_cast<int>(assignments_.size()); }
  const Assignment& assignment(int index) const { return assignments_.at(static_cast<std::size_t>(index)); }
  bool covered(map::CellId cell) const { return covered_[static_cast<std::size_t>(cell)] != 0; }

  // Epoch `problem.epoch`'s planning ended with these subareas (by participant, as the replica
  // holds them): records them and builds every participant's route.
  void recordPlan(const EpochProblem& problem, const std::vector<std::vector<map::CellId>>& subareas);

  // Applies `commit` (already checked by the coordinator) and returns the problem of its epoch.
  // `latest` is the latest committed epoch's problem, `latest_log` its applied turns (robot
  // index in that epoch's order of turns, and the cell or -1 for lazy), for the planning kind.
  EpochProblem applyCommit(const ReplanCommit& commit, const EpochProblem& latest,
                           const std::vector<std::pair<int, int>>& latest_log);

  // Mission indices of the robots whose subareas touch any of `dead` (mission indices), not
  // themselves dead.
  std::vector<int> neighboursOf(const std::vector<int>& dead) const;

 private:
  void markCovered(const std::vector<map::MiniCell>& route, std::uint32_t steps);
  // Marks the cells to re-plan in `region` (per cell): the uncovered cells of the dead and, in
  // an execution re-plan, of the participants, except cells a robot that goes on driving holds.
  void freeCells(const std::vector<int>& dead, const std::vector<std::uint8_t>& participant, bool execution,
                 std::vector<std::uint8_t>& region) const;
  // The participants of an execution re-plan in commit order, each starting where it stopped.
  void placeParticipants(const ReplanCommit& commit, EpochProblem& next) const;
  // The survivors of a planning re-plan with their starts, claims and the kept turns.
  void keepChoices(const ReplanCommit& commit, const std::vector<int>& dead, const EpochProblem& latest,
                   const std::vector<std::pair<int, int>>& latest_log, EpochProblem& next) const;
  // The grid whose free cells are `cells` plus bridges joining every piece to a start.
  std::shared_ptr<const map::CellGrid> regionGrid(std::vector<std::uint8_t> in_region,
                                                  const std::vector<map::CellId>& starts) const;

  const config::Mission* mission_;
  std::vector<Assignment> assignments_;  // by mission index
  std::vector<std::uint8_t> covered_;    // per cell: all four mini-cells driven, as committed
};

// A robot's current cell on `route` after `steps` route steps (steps >= 1).
map::CellId cellAfter(const std::vector<map::MiniCell>& route, std::uint32_t steps, int cols);

}  // namespace dodge::agent
