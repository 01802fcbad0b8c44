#include "dodge/agent/protocol.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/memory_transport.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/policy/dodge_planner.hpp"
#include "dodge/policy/episode.hpp"
#include "dodge/policy/policy_file.hpp"
#include "untrained_policy.hpp"
#include "small_mission.hpp"

namespace dodge::agent {
namespace {

constexpr int kRobots = 4;

using testing_support::smallMission;

using ChooserFactory = std::function<std::unique_ptr<ChoicePolicy>(const config::Mission&, int index)>;

std::unique_ptr<ChoicePolicy> firstCandidate(const config::Mission&, int) {
  return std::make_unique<FirstCandidateChooser>();
}

// Robots 0..3 on one bus; robot k's mission hash is hash + hash_offset[k].
struct Fleet {
  explicit Fleet(BusOptions options = {}, const ChooserFactory& factory = firstCandidate,
                 std::array<std::uint64_t, kRobots> hash_offset = {}, config::Mission m = smallMission())
      : mission(std::move(m)), hash(config::missionHash(mission)), bus(kRobots, options) {
    for (int k = 0; k < kRobots; ++k) {
      robots.push_back(std::make_unique<Protocol>(mission, hash + hash_offset[static_cast<std::size_t>(k)], k,
                                                  1000 + k, factory(mission, k), bus.endpoint(k)));
      bus.attach(k, *robots.back());
    }
  }
  // Ticks every robot and delivers, 10 ms per step, until every robot has planned and the bus
  // is quiet, or `steps` ran out.
  void run(int steps) {
    for (int s = 0; s < steps; ++s) {
      now += std::chrono::milliseconds(10);
      for (auto& r : robots) r->tick(now);
      bus.deliverAll(now);
      if (allPlanned() && bus.queued() == 0) return;
    }
  }
  bool allPlanned() const {
    for (const auto& r : robots) {
      if (r->state() != ProtocolState::planned) return false;
    }
    return true;
  }

  config::Mission mission;
  std::uint64_t hash;
  MemoryBus bus;
  std::vector<std::unique_ptr<Protocol>> robots;
  Clock::time_point now{};
};

testing::AssertionResult replicasAgree(const Fleet& fleet) {
  for (const auto& r : fleet.robots) {
    if (r->state() != ProtocolState::planned) {
      return testing::AssertionFailure() << "robot " << r->myId() << " is " << toString(r->state());
    }
    if (!r->replica().fullCoverage()) return testing::AssertionFailure() << "robot " << r->myId() << ": not covered";
    if (r->digest() != fleet.robots[0]->digest()) {
      return testing::AssertionFailure() << "robot " << r->myId() << "'s digest differs from robot 0's";
    }
    if (r->digestMismatches() != 0) {
      return testing::AssertionFailure() << "robot " << r->myId() << " saw " << r->digestMismatches()
                                         << " diverging digests";
    }
  }
  return testing::AssertionSuccess();
}

// The same chooser played by one process over the whole episode.
plan::Partition singleProcess(const config::Mission& mission, policy::EnvConfig config = {}) {
  FirstCandidateChooser chooser(config);
  policy::CoverageEnv env = missionReplica(mission, chooser.envConfig());
  while (!env.done()) {
    const int robot = env.currentRobot();
    const int node = chooser.choose(env, robot);
    env.step(node);
    chooser.observe(env, robot, node);
  }
  return env.partition();
}

void expectSamePartition(const plan::Partition& a, const plan::Partition& b) {
  ASSERT_EQ(a.subareas.size(), b.subareas.size());
  for (std::size_t k = 0; k < a.subareas.size(); ++k) EXPECT_EQ(a.subareas[k].cells, b.subareas[k].cells) << "robot " << k;
}

TEST(Protocol, FleetInOrderReachesFullCoverageWithIdenticalDigests) {
  Fleet fleet;
  fleet.run(2000);
  EXPECT_TRUE(replicasAgree(fleet));
  for (const auto& r : fleet.robots) EXPECT_EQ(r->rejectedTotal(), 0U) << "robot " << r->myId();
  expectSamePartition(fleet.robots[0]->replica().partition(), singleProcess(fleet.mission));
}

TEST(Protocol, ReorderedAndDuplicatedDeliveryGivesTheInOrderReplica) {
  Fleet in_order;
  in_order.run(2000);
  ASSERT_TRUE(replicasAgree(in_order));
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Fleet fleet(BusOptions{seed, true, 0.3});
    fleet.run(4000);
    EXPECT_TRUE(replicasAgree(fleet)) << "seed " << seed;
    EXPECT_EQ(fleet.robots[0]->digest(), in_order.robots[0]->digest()) << "seed " << seed;
    std::uint64_t duplicates = 0;
    for (const auto& r : fleet.robots) {
      duplicates += r->rejected(Rejection::duplicate_round);
      EXPECT_EQ(r->rejectedTotal(), r->rejected(Rejection::duplicate_round)) << "seed " << seed;
    }
    EXPECT_GT(duplicates, 0U) << "seed " << seed << ": the bus should have duplicated something";
  }
}

// Under the fewest-free turn order a round's turns are not in id order; choices and digests are
// matched by (round, robot) all the same, however the bus delivers them.
TEST(Protocol, AnotherTurnOrderGivesTheSingleProcessReplica) {
  policy::EnvConfig config;
  config.turn_order = policy::TurnOrder::kFewestFreeFirst;
  const ChooserFactory factory = [&](const config::Mission&, int) -> std::unique_ptr<ChoicePolicy> {
    return std::make_unique<FirstCandidateChooser>(config);
  };
  const plan::Partition single = singleProcess(smallMission(), config);
  for (std::uint64_t seed = 0; seed <= 3; ++seed) {
    Fleet fleet(seed == 0 ? BusOptions{} : BusOptions{seed, true, 0.3}, factory);
    fleet.run(4000);
    ASSERT_TRUE(replicasAgree(fleet)) << "seed " << seed;
    expectSamePartition(fleet.robots[0]->replica().partition(), single);
    // Some round went in another order than ids: a turn's robot is not its place in the round.
    const auto log = fleet.robots[0]->appliedLog();
    bool reordered = false;
    for (std::size_t t = 0; t < log.size(); ++t) reordered |= log[t].first != static_cast<int>(t % kRobots);
    EXPECT_TRUE(reordered) << "seed " << seed;
  }
}

TEST(Protocol, RobotOfAnotherMissionIsNeverJoined) {
  Fleet fleet(BusOptions{}, firstCandidate, {0, 0, 0, 1});
  fleet.run(300);
  for (const auto& r : fleet.robots) {
    EXPECT_EQ(r->state(), ProtocolState::joining) << "robot " << r->myId();
    EXPECT_EQ(r->appliedTurns(), 0) << "robot " << r->myId();
    EXPECT_GT(r->rejected(Rejection::other_mission), 0U) << "robot " << r->myId();
  }
  EXPECT_EQ(fleet.bus.published(), fleet.robots.size() * 30);  // heartbeats only, 100 ms apart for 3 s
}

struct Recorder final : Transport {
  void publish(const Heartbeat& m) override { beats.push_back(m); }
  void publish(const NodeChoice& m) override { choices.push_back(m); }
  void publish(const ReplicaDigest& m) override { digests.push_back(m); }
  void publish(const Plan& m) override { plans.push_back(m); }
  void publish(const Progress& m) override { progress.push_back(m); }
  void publish(const ReplanAck&) override {}
  void publish(const ReplanCommit&) override {}
  std::vector<Heartbeat> beats;
  std::vector<NodeChoice> choices;
  std::vector<ReplicaDigest> digests;
  std::vector<Plan> plans;
  std::vector<Progress> progress;
};

// Heartbeats are best effort, so a leaving robot says so more than once.
TEST(Protocol, LeavingIsAnnouncedInSeveralBeats) {
  const config::Mission mission = smallMission();
  Recorder out;
  Protocol me(mission, config::missionHash(mission), 1, 7, std::make_unique<FirstCandidateChooser>(), out);
  me.leave(Clock::time_point{});
  ASSERT_EQ(out.beats.size(), static_cast<std::size_t>(Protocol::kLeavingBeats));
  for (std::size_t k = 0; k < out.beats.size(); ++k) {
    EXPECT_EQ(out.beats[k].state, heartbeat_state::kLeaving);
    if (k > 0) {
      EXPECT_GT(out.beats[k].sequence_number, out.beats[k - 1].sequence_number);
    }
  }
}

// The DDS adaptor is not ready while its endpoints are unmatched: the robot stays joining (and
// chooses nothing) though it has heard every peer, and plans as soon as the transport is ready.
TEST(Protocol, PlanningWaitsUntilTheTransportIsReady) {
  struct Unready final : Transport {
    void publish(const Heartbeat&) override {}
    void publish(const NodeChoice& m) override { choices.push_back(m); }
    void publish(const ReplicaDigest&) override {}
    void publish(const Plan&) override {}
    void publish(const Progress&) override {}
    void publish(const ReplanAck&) override {}
    void publish(const ReplanCommit&) override {}
    bool readyToPlan() override { return ready; }
    bool ready = false;
    std::vector<NodeChoice> choices;
  };
  const config::Mission mission = smallMission();
  const std::uint64_t hash = config::missionHash(mission);
  Unready out;
  Protocol me(mission, hash, 0, 7, std::make_unique<FirstCandidateChooser>(), out);
  Clock::time_point now{};
  for (int step = 0; step < 5; ++step) {
    now += std::chrono::milliseconds(100);
    for (std::uint32_t id : {1U, 2U, 3U}) me.onHeartbeat(Heartbeat{id, 1, 0, heartbeat_state::kJoining, hash, 0, 0}, now);
    me.tick(now);
  }
  EXPECT_EQ(me.state(), ProtocolState::joining);
  EXPECT_TRUE(out.choices.empty());
  out.ready = true;
  me.tick(now + std::chrono::milliseconds(10));
  EXPECT_EQ(me.state(), ProtocolState::planning);
  EXPECT_EQ(out.choices.size(), 1U) << "robot 0 has the first turn";
}

TEST(Protocol, BadMessagesAreCountedByReasonAndNeverTouchTheReplica) {
  const config::Mission mission = smallMission();
  const std::uint64_t hash = config::missionHash(mission);
  Recorder out;
  Protocol me(mission, hash, 1, 7, std::make_unique<FirstCandidateChooser>(), out);
  std::vector<std::string> lines;
  me.setLogSink([&](std::string_view line) { lines.emplace_back(line); });
  const Clock::time_point now{};
  me.tick(now);
  ASSERT_EQ(out.beats.size(), 1U);
  EXPECT_EQ(out.beats[0].robot_id, 1U);
  EXPECT_EQ(out.beats[0].incarnation, 7U);
  EXPECT_EQ(out.beats[0].state, heartbeat_state::kJoining);
  for (std::uint32_t id : {0U, 2U, 3U}) me.onHeartbeat(Heartbeat{id, 1, 0, heartbeat_state::kJoining, hash, 0, 0}, now);
  ASSERT_EQ(me.state(), ProtocolState::planning);
  EXPECT_TRUE(out.choices.empty());  // robot 0 goes first

  // Robot 0's first choice, then ours follows at once.
  FirstCandidateChooser reference;
  policy::CoverageEnv env = missionReplica(mission, reference.envConfig());
  const int cell0 = reference.choose(env, 0);
  me.onChoice(NodeChoice{hash, 0, 1, 0, cell0}, now);
  ASSERT_EQ(me.appliedTurns(), 2);
  ASSERT_EQ(out.choices.size(), 1U);
  EXPECT_EQ(out.choices[0].round, 1U);
  ASSERT_EQ(out.digests.size(), 1U);
  EXPECT_EQ(out.digests[0].digest, me.digest());
  env.step(cell0);
  env.step(out.choices[0].cell);

  const std::uint64_t digest = me.digest();
  const int cells = me.replica().cells();
  const auto expectRejected = [&](Rejection reason, const NodeChoice& bad, const std::string& needle) {
    const std::uint64_t before = me.rejected(reason);
    const std::size_t logged = lines.size();
    me.onChoice(bad, now);
    EXPECT_EQ(me.rejected(reason), before + 1) << toString(reason);
    EXPECT_EQ(me.digest(), digest) << toString(reason);
    EXPECT_EQ(me.appliedTurns(), 2) << toString(reason);
    ASSERT_EQ(lines.size(), logged + (before == 0 ? 1 : 0)) << toString(reason);
    if (before == 0) {
      EXPECT_NE(lines.back().find(needle), std::string::npos) << lines.back();
    }
  };
  const int far = env.start(0);  // robot 0's start: never a candidate of robot 2
  expectRejected(Rejection::unknown_robot, NodeChoice{hash, 0, 1, 9, far}, "robot 1: dropped (unknown robot): choice from robot 9");
  expectRejected(Rejection::other_mission, NodeChoice{hash + 1, 0, 1, 2, far}, "mission hash");
  // A later epoch is held until its commit, but not one further ahead than any mission runs.
  expectRejected(Rejection::other_epoch, NodeChoice{hash, 100, 1, 2, far}, "epoch 100, this robot is in epoch 0");
  expectRejected(Rejection::cell_out_of_range, NodeChoice{hash, 0, 1, 2, cells}, "cell 64, expected -1 (lazy) or 0..63");
  expectRejected(Rejection::cell_out_of_range, NodeChoice{hash, 0, 1, 2, -2}, "");
  expectRejected(Rejection::illegal_cell, NodeChoice{hash, 0, 1, 2, far}, "is not one of its candidates");
  expectRejected(Rejection::duplicate_round, NodeChoice{hash, 0, 1, 0, cell0}, "already taken in");
  expectRejected(Rejection::conflicting_choice, NodeChoice{hash, 0, 1, 0, kCellLazy}, "was taken in for that turn");
  expectRejected(Rejection::conflicting_choice, NodeChoice{hash, 0, 2, 1, kCellLazy}, "");  // our own, unmade
  expectRejected(Rejection::stale_round, NodeChoice{hash, 0, 0, 2, far}, "round out of 1..");
  expectRejected(Rejection::stale_round, NodeChoice{hash, 0, 1000000, 2, kCellLazy}, "");
  // A heartbeat of another mission is dropped too and does not count as heard.
  me.onHeartbeat(Heartbeat{2, 1, 1, heartbeat_state::kJoining, hash + 1, 0, 0}, now);
  EXPECT_EQ(me.rejected(Rejection::other_mission), 2U);
  EXPECT_EQ(me.digest(), digest);

  // A legal choice of robot 2 still applies after its illegal one was dropped.
  const int cell2 = reference.choose(env, 2);
  me.onChoice(NodeChoice{hash, 0, 1, 2, cell2}, now);
  EXPECT_EQ(me.appliedTurns(), 3);
  EXPECT_NE(me.digest(), digest);
}

TEST(Protocol, EarlyChoicesAreBufferedUntilTheirTurn) {
  const config::Mission mission = smallMission();
  const std::uint64_t hash = config::missionHash(mission);
  Recorder out;
  Protocol me(mission, hash, 3, 1, std::make_unique<FirstCandidateChooser>(), out);
  FirstCandidateChooser reference;
  policy::CoverageEnv env = missionReplica(mission, reference.envConfig());
  std::vector<NodeChoice> round1;
  for (std::uint32_t id = 0; id < 3; ++id) {
    const int cell = reference.choose(env, static_cast<int>(id));
    round1.push_back(NodeChoice{hash, 0, 1, id, cell});
    env.step(cell);
  }
  const Clock::time_point now{};
  // Newest first, and before anyone was heard: nothing is applied yet.
  for (auto it = round1.rbegin(); it != round1.rend(); ++it) me.onChoice(*it, now);
  EXPECT_EQ(me.appliedTurns(), 0);
  // A digest ahead of the replica is checked when its turn is applied.
  me.onDigest(ReplicaDigest{hash, 0, 1, 1, 999}, now);
  EXPECT_EQ(me.digestMismatches(), 0U);
  for (std::uint32_t id = 0; id < 3; ++id) me.onHeartbeat(Heartbeat{id, 1, 0, heartbeat_state::kJoining, hash, 0, 0}, now);
  EXPECT_EQ(me.appliedTurns(), 4);  // the three, then ours
  ASSERT_EQ(out.choices.size(), 1U);
  env.step(reference.choose(env, 3));
  EXPECT_EQ(me.digest(), replicaDigest(env));
  EXPECT_EQ(me.digestMismatches(), 1U);
  // A peer whose replica disagrees is noticed; one that agrees is not.
  me.onDigest(ReplicaDigest{hash, 0, 1, 2, 12345}, now);
  EXPECT_EQ(me.digestMismatches(), 2U);
  me.onDigest(ReplicaDigest{hash, 0, 1, 3, me.digest()}, now);
  EXPECT_EQ(me.digestMismatches(), 2U);
}

// A policy file of freshly initialised weights (as in dodge_planner_test).
std::filesystem::path untrainedPolicy() {
  return testing_support::writeUntrainedPolicy(std::filesystem::temp_directory_path() /
                                               ("dodge-agent-untrained-" + std::to_string(::getpid()) + ".policy"));
}

TEST(Protocol, PolicyChoosersReachFullCoverageWithIdenticalDigests) {
  const auto path = untrainedPolicy();
  const auto loaded = std::make_shared<const policy::LoadedPolicy>(policy::loadPolicy(path));
  std::filesystem::remove(path);
  const ChooserFactory factory = [&](const config::Mission& mission, int index) -> std::unique_ptr<ChoicePolicy> {
    const policy::CoverageEnv env = missionReplica(mission, loaded->config.envConfig(false));
    return std::make_unique<PolicyChooser>(loaded, env, index);
  };
  Fleet fleet(BusOptions{5, true, 0.2}, factory);
  fleet.run(20000);
  EXPECT_TRUE(replicasAgree(fleet));
  // The same plan as one process playing every robot greedily.
  policy::CoverageEnv env = missionReplica(fleet.mission, loaded->config.envConfig(false));
  policy::EpisodeRunner<float> runner(loaded->config);
  runner.play(loaded->params, env, policy::Decoding::kGreedy, nullptr, false);
  EXPECT_EQ(fleet.robots[0]->digest(), replicaDigest(env));
}

// On blocks the wire carries block choices; every replica agrees, and the plan each robot makes
// of its replica is the single-process learned planner's with the same block size.
TEST(Protocol, ABlockPlanMatchesTheSingleProcessPlanner) {
  const auto path = untrainedPolicy();
  const auto loaded = std::make_shared<const policy::LoadedPolicy>(policy::loadPolicy(path));
  const ChooserFactory factory = [&](const config::Mission& mission, int index) -> std::unique_ptr<ChoicePolicy> {
    return std::make_unique<PolicyChooser>(loaded, missionReplica(mission, loaded->config.envConfig(false)), index);
  };
  config::Mission mission = smallMission();
  mission.planning.block = 2;
  Fleet fleet(BusOptions{5, true, 0.2}, factory, {}, mission);
  fleet.run(20000);
  ASSERT_TRUE(replicasAgree(fleet));
  const Protocol& robot = *fleet.robots[0];
  EXPECT_EQ(robot.problem().block, 2);
  EXPECT_EQ(robot.replica().cells(), 16);  // 4 x 4 blocks
  const plan::Partition fleet_plan = epochPartition(robot.problem(), robot.replica(), fleet.mission.planning.post_pass);
  policy::DodgeOptions o{path, false};
  o.block = 2;
  const policy::DodgePlanner planner(o);
  const plan::Partition single = planner.plan({&fleet.mission.grid, robot.problem().starts, 1});
  ASSERT_EQ(fleet_plan.subareas.size(), single.subareas.size());
  for (std::size_t k = 0; k < single.subareas.size(); ++k) EXPECT_EQ(fleet_plan.subareas[k].cells, single.subareas[k].cells) << k;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dodge::agent
