// The re-planning agreement alone (replan_coordinator.hpp), driven by hand-made messages and
// times: four robots (ids 1..4) on a 4x4 map, each holding one 2x2 quadrant as epoch 0's plan.
// A fake LocalRobot stands for the rest of the robot; a recording Transport catches what the
// coordinator publishes.

#include "dodge/agent/replan_coordinator.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "dodge/agent/replan.hpp"
#include "dodge/config/mission.hpp"
#include "temp_dir.hpp"

namespace dodge::agent {
namespace {

using namespace std::chrono_literals;

config::Mission quadrantMission(const std::string& participants = "all") {
  // A folder of this process's own: ctest runs the tests of this file in parallel processes,
  // and one writing the map while another reads it made a reader see an empty map.
  static const testing_support::TempDir folder;
  const std::filesystem::path dir = folder.path();
  if (!std::filesystem::exists(dir / "open4.txt")) folder.write("open4.txt", "....\n....\n....\n....\n");
  const std::string yaml =
      "map: {file: open4.txt}\n"
      "robots:\n"
      "  - {id: 1, start: {cell: [0, 0]}}\n"
      "  - {id: 2, start: {cell: [0, 3]}}\n"
      "  - {id: 3, start: {cell: [3, 0]}}\n"
      "  - {id: 4, start: {cell: [3, 3]}}\n"
      "timing: {heartbeat_period_ms: 50, dead_after_ms: 300, start_timeout_s: 10}\n"
      "replan: {participants: " + participants + "}\n";
  return config::parseMission(yaml, "quadrants.yaml", dir);
}

// Epoch 0's plan: robot k holds the quadrant of its start.
std::vector<std::vector<map::CellId>> quadrants() {
  return {{0, 1, 4, 5}, {2, 3, 6, 7}, {8, 9, 12, 13}, {10, 11, 14, 15}};
}

class FakeRobot final : public LocalRobot {
 public:
  const EpochProblem& problem() const override { return problem_; }
  bool planned() const override { return planned_; }
  std::vector<std::pair<int, int>> appliedLog() const override { return log_; }
  bool planningBegan() const override { return began_; }
  bool hasPlan() const override { return has_plan_; }
  RouteCut routeCut() const override { return cut_; }
  void stopDriving(Clock::time_point) override { driving_ = false; }
  void resumeDriving(Clock::time_point) override { driving_ = true; }
  void stopForGood(Clock::time_point) override {
    driving_ = false;
    gone_ = true;
  }
  void startEpoch(EpochProblem problem) override {
    // As Protocol::startEpoch: a fresh epoch, nothing applied yet.
    problem_ = std::move(problem);
    planned_ = false;
    log_.clear();
    started_.push_back(problem_);
  }

  EpochProblem problem_;
  bool planned_ = true;
  std::vector<std::pair<int, int>> log_;
  bool began_ = true;
  bool has_plan_ = true;
  RouteCut cut_{0, 5};
  bool driving_ = true;
  bool gone_ = false;
  std::vector<EpochProblem> started_;
};

class Outbox final : public Transport {
 public:
  void publish(const Heartbeat&) override {}
  void publish(const NodeChoice&) override {}
  void publish(const ReplicaDigest&) override {}
  void publish(const Plan&) override {}
  void publish(const Progress&) override {}
  void publish(const ReplanAck& m) override { acks.push_back(m); }
  void publish(const ReplanCommit& m) override { commits.push_back(m); }
  std::vector<ReplanAck> acks;
  std::vector<ReplanCommit> commits;
};

// One robot's coordinator with epoch 0 planned and recorded.
struct Party {
  explicit Party(int id, const std::string& participants = "all")
      : mission(quadrantMission(participants)),
        hash(config::missionHash(mission)),
        ledger(mission),
        coordinator(mission, hash, id, out, ledger, local) {
    local.problem_ = missionProblem(mission);
    ledger.recordPlan(local.problem_, quadrants());
  }
  ReplanAck ack(std::uint32_t from, std::vector<std::uint32_t> dead, std::uint32_t covered = 3, bool complete = true,
                std::uint32_t epoch = 1) const {
    ReplanAck a;
    a.mission_hash = hash;
    a.epoch = epoch;
    a.robot_id = from;
    a.dead_ids = std::move(dead);
    a.route_epoch = 0;
    a.planning_complete = complete;
    a.applied_turns = 12;
    a.mini_cells_covered = covered;
    return a;
  }
  ReplanCommit commit(std::uint32_t coordinator_id, std::vector<std::uint32_t> dead, std::vector<std::uint32_t> participants,
                      std::uint32_t epoch = 1) const {
    ReplanCommit c;
    c.mission_hash = hash;
    c.epoch = epoch;
    c.coordinator_id = coordinator_id;
    c.execution = true;
    c.cuts.assign(participants.size(), 2);
    c.dead_progress.assign(dead.size(), 1);
    c.dead_ids = std::move(dead);
    c.participant_ids = std::move(participants);
    return c;
  }
  Progress progress(std::uint32_t from, std::uint32_t covered) const {
    Progress p;
    p.mission_hash = hash;
    p.robot_id = from;
    p.mini_cells_covered = covered;
    return p;
  }
  config::Mission mission;
  std::uint64_t hash;
  Outbox out;
  FleetLedger ledger;
  FakeRobot local;
  ReplanCoordinator coordinator;
  Clock::time_point now = Clock::time_point{} + 10s;
};

std::vector<map::CellId> freeCells(const EpochProblem& p) {
  std::vector<map::CellId> cells;
  for (map::CellId c = 0; c < p.grid->size(); ++c) {
    if (p.grid->isFree(c)) cells.push_back(c);
  }
  return cells;
}

void expectSameProblem(const EpochProblem& a, const EpochProblem& b) {
  EXPECT_EQ(a.epoch, b.epoch);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.starts, b.starts);
  EXPECT_EQ(a.claims, b.claims);
  EXPECT_EQ(freeCells(a), freeCells(b));
}

TEST(ReplanCoordinator, ADeathBeforeTheCommitGrowsTheDeadSetAndTheCommitHoldsBoth) {
  Party p(1);  // robot 1 coordinates: the lowest id alive
  p.coordinator.onProgress(p.progress(4, 6));
  p.coordinator.onProgress(p.progress(3, 7));
  EXPECT_TRUE(p.coordinator.declareDead({3}, p.now, "silent"));  // robot 4, index 3
  p.coordinator.afterDetection(p.now);
  ASSERT_EQ(p.out.acks.size(), 1U);
  EXPECT_EQ(p.out.acks[0].epoch, 1U);
  EXPECT_EQ(p.out.acks[0].dead_ids, std::vector<std::uint32_t>{4});
  EXPECT_EQ(p.out.acks[0].mini_cells_covered, 5U);
  EXPECT_TRUE(p.coordinator.stopped());
  EXPECT_FALSE(p.local.driving_);
  p.coordinator.onAck(p.ack(2, {4}), p.now);
  EXPECT_TRUE(p.out.commits.empty()) << "robot 3 has not acked";
  // Robot 3 dies before acking: D grows, this robot acks again, the commit waits for robot 2.
  p.coordinator.declareDead({2}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  ASSERT_EQ(p.out.acks.size(), 2U);
  EXPECT_EQ(p.out.acks[1].epoch, 1U);
  EXPECT_EQ(p.out.acks[1].dead_ids, (std::vector<std::uint32_t>{3, 4}));
  EXPECT_TRUE(p.out.commits.empty()) << "robot 2's ack is for the smaller dead set";
  p.coordinator.onAck(p.ack(2, {3, 4}, 9), p.now);
  ASSERT_EQ(p.out.commits.size(), 1U);
  const ReplanCommit& c = p.out.commits[0];
  EXPECT_EQ(c.epoch, 1U);
  EXPECT_EQ(c.coordinator_id, 1U);
  EXPECT_EQ(c.dead_ids, (std::vector<std::uint32_t>{3, 4}));
  EXPECT_TRUE(c.execution);
  EXPECT_EQ(c.participant_ids, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(c.cuts, (std::vector<std::uint32_t>{5, 9}));
  EXPECT_EQ(c.dead_progress, (std::vector<std::uint32_t>{7, 6}));
  // Applied here too: epoch 1 is planned by robots 1 and 2, which take the dead quadrants.
  EXPECT_EQ(p.coordinator.committedEpoch(), 1U);
  EXPECT_FALSE(p.coordinator.stopped());
  ASSERT_EQ(p.local.started_.size(), 1U);
  EXPECT_EQ(p.local.started_[0].ids, (std::vector<int>{1, 2}));
  EXPECT_FALSE(p.local.driving_) << "a participant re-plans instead of driving on";
  EXPECT_TRUE(p.ledger.assignment(2).subarea.empty());
  EXPECT_TRUE(p.ledger.assignment(3).subarea.empty());
}

TEST(ReplanCoordinator, ADeathAfterTheCommitStartsTheNextEpoch) {
  Party p(2);  // not the coordinator
  p.coordinator.declareDead({3}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  ASSERT_EQ(p.out.acks.size(), 1U);
  p.coordinator.onCommit(p.commit(1, {4}, {1, 2, 3}), p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 1U);
  p.local.planned_ = true;  // epoch 1 planned
  p.coordinator.declareDead({2}, p.now + 1s, "silent");
  p.coordinator.afterDetection(p.now + 1s);
  ASSERT_EQ(p.out.acks.size(), 2U);
  EXPECT_EQ(p.out.acks[1].epoch, 2U);
  EXPECT_EQ(p.out.acks[1].dead_ids, (std::vector<std::uint32_t>{3, 4}));
  EXPECT_TRUE(p.out.commits.empty()) << "robot 1 coordinates";
}

TEST(ReplanCoordinator, ADeathLearnedBetweenAckAndCommitIsAckedForTheNextEpochOnTheCommit) {
  Party p(2);
  p.coordinator.declareDead({3}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  // Catching up after a stall: a peer's ack says robot 3 is dead too; this robot waits for news.
  p.coordinator.holdOff(p.now + 1s);
  p.coordinator.onAck(p.ack(1, {3, 4}), p.now);
  EXPECT_EQ(p.coordinator.dead(), (std::vector<int>{2, 3}));
  EXPECT_EQ(p.out.acks.size(), 1U) << "no ack while holding off";
  // The commit for robot 4 alone comes: applied, then epoch 2 is acked at once for robot 3.
  p.coordinator.onCommit(p.commit(1, {4}, {1, 2, 3}), p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 1U);
  ASSERT_EQ(p.out.acks.size(), 2U);
  EXPECT_EQ(p.out.acks[1].epoch, 2U);
  EXPECT_EQ(p.out.acks[1].dead_ids, (std::vector<std::uint32_t>{3, 4}));
  EXPECT_FALSE(p.out.acks[1].planning_complete) << "epoch 1 has only just started";
}

TEST(ReplanCoordinator, ADeadCoordinatorIsHandedOverToTheNextLowestRobot) {
  Party p(2);
  p.coordinator.declareDead({3}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  p.coordinator.onAck(p.ack(3, {4}), p.now);
  EXPECT_TRUE(p.out.commits.empty()) << "robot 1 coordinates while alive";
  // Robot 1 falls silent before committing: robot 2 takes over once robot 3 acks the new set.
  p.coordinator.declareDead({0}, p.now + 1s, "silent");
  p.coordinator.afterDetection(p.now + 1s);
  ASSERT_EQ(p.out.acks.size(), 2U);
  EXPECT_EQ(p.out.acks[1].dead_ids, (std::vector<std::uint32_t>{1, 4}));
  EXPECT_TRUE(p.out.commits.empty()) << "robot 3's ack is for the old dead set";
  p.coordinator.onAck(p.ack(3, {1, 4}), p.now + 1s);
  ASSERT_EQ(p.out.commits.size(), 1U);
  EXPECT_EQ(p.out.commits[0].coordinator_id, 2U);
  EXPECT_EQ(p.out.commits[0].dead_ids, (std::vector<std::uint32_t>{1, 4}));
  EXPECT_EQ(p.out.commits[0].participant_ids, (std::vector<std::uint32_t>{2, 3}));
}

// Robot 2 falsely suspected robot 1 and committed epoch 1 without it; robot 1 committed epoch 1
// with the smaller dead set. Robot 3 ends with robot 1's commit whichever order they come in.
TEST(ReplanCoordinator, OfConflictingCommitsTheSmallerDeadSetWinsInEitherOrder) {
  Party only_winner(3);
  only_winner.coordinator.onCommit(only_winner.commit(1, {4}, {1, 2, 3}), only_winner.now);
  ASSERT_EQ(only_winner.local.started_.size(), 1U);

  Party loser_first(3);
  loser_first.coordinator.onCommit(loser_first.commit(2, {1, 4}, {2, 3}), loser_first.now);
  EXPECT_EQ(loser_first.local.problem_.ids, (std::vector<int>{2, 3}));
  loser_first.coordinator.onCommit(loser_first.commit(1, {4}, {1, 2, 3}), loser_first.now);
  EXPECT_EQ(loser_first.coordinator.committedEpoch(), 1U);
  // Rolled back to epoch 0, then robot 1's commit applied.
  ASSERT_EQ(loser_first.local.started_.size(), 3U);
  EXPECT_EQ(loser_first.local.started_[1].epoch, 0U);
  expectSameProblem(loser_first.local.problem_, only_winner.local.problem_);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(loser_first.ledger.assignment(k).subarea, only_winner.ledger.assignment(k).subarea) << "robot index " << k;
  }

  Party winner_first(3);
  winner_first.coordinator.onCommit(winner_first.commit(1, {4}, {1, 2, 3}), winner_first.now);
  winner_first.coordinator.onCommit(winner_first.commit(2, {1, 4}, {2, 3}), winner_first.now);
  EXPECT_EQ(winner_first.local.started_.size(), 1U) << "the losing commit changes nothing";
  expectSameProblem(winner_first.local.problem_, only_winner.local.problem_);
}

// The same for a death during planning: after the switch, the turns kept are those of the epoch
// the losing commit had replaced, not of its restart (which has applied none).
TEST(ReplanCoordinator, ASwitchToAWinningPlanningCommitKeepsTheTurnsOfTheEpochBefore) {
  const auto planningCommit = [](const Party& p, std::uint32_t coordinator_id, std::vector<std::uint32_t> dead,
                                 std::vector<std::uint32_t> participants) {
    ReplanCommit c = p.commit(coordinator_id, std::move(dead), std::move(participants));
    c.execution = false;
    c.cuts.clear();
    c.keep_turns = 6;
    return c;
  };
  const std::vector<std::pair<int, int>> turns{{0, 1}, {1, 2}, {2, 8}, {3, 11}, {0, 4}, {1, 7}, {2, 12}};
  Party only_winner(3);
  only_winner.local.planned_ = false;
  only_winner.local.log_ = turns;
  only_winner.coordinator.onCommit(planningCommit(only_winner, 1, {4}, {1, 2, 3}), only_winner.now);
  ASSERT_EQ(only_winner.local.started_.size(), 1U);
  EXPECT_EQ(only_winner.local.problem_.claims, (std::vector<std::vector<map::CellId>>{{1, 4}, {2, 7}, {8}}));

  Party loser_first(3);
  loser_first.local.planned_ = false;
  loser_first.local.log_ = turns;
  loser_first.coordinator.onCommit(planningCommit(loser_first, 2, {1, 4}, {2, 3}), loser_first.now);
  loser_first.coordinator.onCommit(planningCommit(loser_first, 1, {4}, {1, 2, 3}), loser_first.now);
  ASSERT_EQ(loser_first.local.started_.size(), 3U);
  expectSameProblem(loser_first.local.problem_, only_winner.local.problem_);
}

TEST(ReplanCoordinator, CommitsOfOneEpochWithEqualDeadSetsGoToTheLowerCoordinator) {
  Party p(1);
  EXPECT_TRUE(commitWins(p.commit(1, {4}, {1, 2, 3}), p.commit(2, {3}, {1, 2, 4})));
  EXPECT_FALSE(commitWins(p.commit(2, {3}, {1, 2, 4}), p.commit(1, {4}, {1, 2, 3})));
  EXPECT_TRUE(commitWins(p.commit(2, {4}, {1, 2, 3}), p.commit(1, {1, 4}, {2, 3})));
  EXPECT_FALSE(commitWins(p.commit(1, {4}, {1, 2, 3}), p.commit(1, {4}, {1, 2, 3})));
}

TEST(ReplanCoordinator, ARobotNamedDeadStopsForGoodAndIgnoresWhatFollows) {
  Party in_commit(3);
  in_commit.coordinator.onCommit(in_commit.commit(1, {3, 4}, {1, 2}), in_commit.now);
  EXPECT_TRUE(in_commit.coordinator.selfDead());
  EXPECT_TRUE(in_commit.local.gone_);
  EXPECT_EQ(in_commit.coordinator.committedEpoch(), 0U);
  in_commit.coordinator.onAck(in_commit.ack(1, {4}), in_commit.now);
  in_commit.coordinator.afterDetection(in_commit.now);
  EXPECT_TRUE(in_commit.out.acks.empty());
  EXPECT_TRUE(in_commit.local.started_.empty());

  Party in_ack(3);
  in_ack.coordinator.onAck(in_ack.ack(1, {3}), in_ack.now);
  EXPECT_TRUE(in_ack.coordinator.selfDead());
  EXPECT_TRUE(in_ack.out.acks.empty());
}

TEST(ReplanCoordinator, ACommitAheadIsHeldUntilTheOneBeforeIt) {
  Party p(3);
  const ReplanCommit first = p.commit(1, {4}, {1, 2, 3});
  ReplanCommit second = p.commit(1, {1, 4}, {2, 3}, 2);
  second.parent = commitDigest(first);
  p.coordinator.onCommit(second, p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 0U);
  EXPECT_TRUE(p.local.started_.empty());
  p.coordinator.onCommit(first, p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 2U);
  ASSERT_EQ(p.local.started_.size(), 2U);
  EXPECT_EQ(p.local.started_[1].ids, (std::vector<int>{2, 3}));
}

TEST(ReplanCoordinator, CommitsBeforePlanningBeganAreHeld) {
  Party p(3);
  p.local.began_ = false;  // a restarted process, still joining
  const ReplanCommit first = p.commit(1, {4}, {1, 2, 3});
  ReplanCommit second = p.commit(1, {1, 4}, {2, 3}, 2);
  second.parent = commitDigest(first);
  p.coordinator.onCommit(second, p.now);
  p.coordinator.onCommit(first, p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 0U);
  EXPECT_TRUE(p.local.started_.empty());
  p.local.began_ = true;
  p.coordinator.onCommit(first, p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 2U) << "the held epoch 2 follows epoch 1";
  // A commit that names it dead reaches it even while it joins.
  Party q(3);
  q.local.began_ = false;
  q.coordinator.onCommit(q.commit(1, {3}, {1, 2, 4}), q.now);
  EXPECT_TRUE(q.coordinator.selfDead());
}

TEST(ReplanCoordinator, MalformedCommitsAndStaleAcksChangeNothing) {
  Party p(2);
  ReplanCommit unknown = p.commit(1, {4}, {1, 2, 9});
  ReplanCommit short_cuts = p.commit(1, {4}, {1, 2, 3});
  short_cuts.cuts.pop_back();
  ReplanCommit other_mission = p.commit(1, {4}, {1, 2, 3});
  other_mission.mission_hash ^= 1;
  ReplanCommit no_progress = p.commit(1, {4}, {1, 2, 3});
  no_progress.dead_progress.clear();
  for (const auto& c : {unknown, short_cuts, other_mission, no_progress}) p.coordinator.onCommit(c, p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 0U);
  EXPECT_TRUE(p.coordinator.dead().empty());
  p.coordinator.onAck(p.ack(1, {4}, 3, true, 2), p.now);  // an epoch past the next
  EXPECT_TRUE(p.coordinator.dead().empty());
  EXPECT_TRUE(p.out.acks.empty());
}

TEST(ReplanCoordinator, ADeathDuringPlanningCommitsAPlanningReplanKeepingTheTurnsEveryoneHas) {
  Party p(1);
  p.local.planned_ = false;  // epoch 0 still being planned
  p.local.has_plan_ = false;
  p.local.log_ = {{0, 1}, {1, 2}, {2, 8}, {3, 11}, {0, 4}};
  p.coordinator.declareDead({3}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  ASSERT_EQ(p.out.acks.size(), 1U);
  EXPECT_FALSE(p.out.acks[0].planning_complete);
  EXPECT_EQ(p.out.acks[0].applied_turns, 5U);
  ReplanAck a2 = p.ack(2, {4}, 0, false);
  a2.applied_turns = 4;
  p.coordinator.onAck(a2, p.now);
  p.coordinator.onAck(p.ack(3, {4}, 0, false), p.now);
  ASSERT_EQ(p.out.commits.size(), 1U);
  const ReplanCommit& c = p.out.commits[0];
  EXPECT_FALSE(c.execution);
  EXPECT_EQ(c.keep_turns, 4U);
  EXPECT_TRUE(c.cuts.empty());
  EXPECT_EQ(c.participant_ids, (std::vector<std::uint32_t>{1, 2, 3}));
  ASSERT_EQ(p.local.started_.size(), 1U) << "a planning re-plan needs no recorded plan";
  // The first four turns are kept but robot 4's (index 3) choice: cells 1, 2 and 8.
  EXPECT_EQ(p.local.started_[0].claims, (std::vector<std::vector<map::CellId>>{{1}, {2}, {8}}));
}

TEST(ReplanCoordinator, AnExecutionCommitBeforeAnyPlanIsDropped) {
  Party p(2);
  p.local.has_plan_ = false;
  p.coordinator.onCommit(p.commit(1, {4}, {1, 2, 3}), p.now);
  EXPECT_EQ(p.coordinator.committedEpoch(), 0U);
  EXPECT_TRUE(p.local.started_.empty());
}

TEST(ReplanCoordinator, ARobotThatDroveItsWholeRouteNeedsNoReplan) {
  Party p(1);
  p.coordinator.onProgress(p.progress(4, 16));  // robot 4's route: 4 cells, 16 mini-cells
  EXPECT_TRUE(p.coordinator.routeDriven(3));
  EXPECT_FALSE(p.coordinator.routeDriven(2));
  p.coordinator.declareDead({3}, p.now, "left, its route driven");
  p.coordinator.afterDetection(p.now);
  EXPECT_TRUE(p.out.acks.empty());
  EXPECT_TRUE(p.local.driving_);
  // But once a peer has started an ack for it, this robot joins it.
  p.coordinator.onAck(p.ack(2, {4}), p.now);
  ASSERT_EQ(p.out.acks.size(), 1U);
  EXPECT_EQ(p.out.acks[0].dead_ids, std::vector<std::uint32_t>{4});
}

TEST(ReplanCoordinator, HoldingOffDefersTheCommitUntilTheNewsAreIn) {
  Party p(1);
  p.coordinator.declareDead({3}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  p.coordinator.holdOff(p.now + 500ms);
  p.coordinator.onAck(p.ack(2, {4}), p.now);
  p.coordinator.onAck(p.ack(3, {4}), p.now);
  EXPECT_TRUE(p.out.commits.empty());
  p.coordinator.afterDetection(p.now + 500ms);
  ASSERT_EQ(p.out.commits.size(), 1U);
}

TEST(ReplanCoordinator, WithNeighboursOnlyTheDeadRobotsNeighboursReplanAndTheOthersDriveOn) {
  // Robot 1 (index 0) dies; its quadrant touches those of robots 2 and 3, not robot 4's.
  Party p(2, "neighbours");  // coordinates once robot 1 is dead
  p.coordinator.declareDead({0}, p.now, "silent");
  p.coordinator.afterDetection(p.now);
  p.coordinator.onAck(p.ack(3, {1}), p.now);
  p.coordinator.onAck(p.ack(4, {1}), p.now);
  ASSERT_EQ(p.out.commits.size(), 1U);
  EXPECT_EQ(p.out.commits[0].participant_ids, (std::vector<std::uint32_t>{2, 3}));

  Party q(4, "neighbours");
  q.coordinator.declareDead({0}, q.now, "silent");
  q.coordinator.afterDetection(q.now);
  EXPECT_FALSE(q.local.driving_);
  q.coordinator.onCommit(p.out.commits[0], q.now);
  EXPECT_EQ(q.coordinator.committedEpoch(), 1U);
  EXPECT_TRUE(q.local.driving_) << "a robot not taking part drives on";
  EXPECT_FALSE(q.coordinator.stopped());
  EXPECT_EQ(q.local.started_.at(0).ids, (std::vector<int>{2, 3}));
}

// A partition into {1, 2} and {3, 4}: each half declares the other dead and commits epoch 1 on
// its own. When they hear each other again, the commit that wins ({1, 2}'s: equal dead sets,
// lower coordinator) is kept everywhere: its half ignores the loser's commits, even those that
// name it dead, and the losing half stops.
TEST(ReplanCoordinator, AfterAPartitionHealsTheLosingHalfStopsAndTheWinningHalfIgnoresTheLosersCommits) {
  Party winner(2);
  const ReplanCommit a = winner.commit(1, {3, 4}, {1, 2});
  const ReplanCommit b = winner.commit(3, {1, 2}, {3, 4});
  ReplanCommit b2 = winner.commit(3, {1, 2, 4}, {3}, 2);  // the losing half lost robot 4 meanwhile
  b2.parent = commitDigest(b);
  winner.coordinator.onCommit(a, winner.now);
  winner.coordinator.onCommit(b2, winner.now);
  winner.coordinator.onCommit(b, winner.now);
  EXPECT_FALSE(winner.coordinator.selfDead());
  EXPECT_FALSE(winner.local.gone_);
  EXPECT_EQ(winner.coordinator.committedEpoch(), 1U);
  EXPECT_EQ(winner.local.started_.size(), 1U) << "the losing branch changes nothing";
  EXPECT_EQ(winner.local.problem_.ids, (std::vector<int>{1, 2}));

  Party loser(4);
  loser.coordinator.onCommit(b, loser.now);
  EXPECT_FALSE(loser.coordinator.selfDead());
  loser.coordinator.onCommit(a, loser.now);
  EXPECT_TRUE(loser.coordinator.selfDead());
  EXPECT_TRUE(loser.local.gone_);
}

// The winning half lost a robot during the partition too: its epoch 2 follows its epoch 1, so a
// robot of the losing half that hears epoch 2 first holds it and stops on epoch 1.
TEST(ReplanCoordinator, ACommitOfAnotherBranchIsHeldUntilItsParentIsJudged) {
  Party loser(3);
  const ReplanCommit a = loser.commit(1, {3, 4}, {1, 2});
  ReplanCommit a2 = loser.commit(1, {2, 3, 4}, {1}, 2);
  a2.parent = commitDigest(a);
  const ReplanCommit b = loser.commit(3, {1, 2}, {3, 4});
  loser.coordinator.onCommit(b, loser.now);
  loser.coordinator.onCommit(a2, loser.now);
  EXPECT_FALSE(loser.coordinator.selfDead()) << "epoch 2 of a branch this robot does not follow";
  EXPECT_EQ(loser.coordinator.committedEpoch(), 1U);
  loser.coordinator.onCommit(a, loser.now);
  EXPECT_TRUE(loser.coordinator.selfDead());

  Party winner(2);
  winner.coordinator.onCommit(a, winner.now);
  winner.coordinator.onCommit(b, winner.now);
  EXPECT_FALSE(winner.coordinator.selfDead());
  // A commit whose parent is another commit of its epoch's branch is the one applied next.
  winner.coordinator.onCommit(a2, winner.now);
  EXPECT_TRUE(winner.coordinator.selfDead()) << "robot 2 is in epoch 2's dead set";
}

}  // namespace
}  // namespace dodge::agent
