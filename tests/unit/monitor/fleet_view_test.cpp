#include "dodge/monitor/fleet_view.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "dodge/config/mission.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/monitor/live_state.hpp"
#include "dodge/monitor/report.hpp"
#include "dodge/monitor/verdict.hpp"
#include "dodge/monitor/terminal_view.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/plan/voronoi_planner.hpp"
#include "dodge/route/stc.hpp"
#include "temp_dir.hpp"
#include "small_mission.hpp"

namespace dodge::monitor {
namespace {

namespace hs = agent::heartbeat_state;
using std::chrono::milliseconds;

constexpr int kRobots = 4;
constexpr std::uint64_t kDigest = 42;

using testing_support::smallMission;

// Robot k's plan over `cells` as the robot would publish it: its STC route from its start.
agent::Plan makePlan(const config::Mission& mission, std::uint64_t hash, int k, const std::vector<map::CellId>& cells,
                     std::uint32_t epoch = 0, std::uint64_t digest = kDigest) {
  const map::CellGrid& grid = mission.grid;
  const auto& robot = mission.robots[static_cast<std::size_t>(k)];
  const route::Route route = route::buildStcRoute(grid, cells, grid.id(robot.cell));
  agent::Plan plan;
  plan.mission_hash = hash;
  plan.epoch = epoch;
  plan.robot_id = static_cast<std::uint32_t>(robot.id);
  plan.subarea_cells.assign(cells.begin(), cells.end());
  for (const auto& w : route.waypoints) plan.route.push_back({w.row, w.col});
  plan.replica_digest = digest;
  return plan;
}

agent::Progress progressAt(const agent::Plan& plan, std::uint32_t covered) {
  return {plan.mission_hash, plan.epoch, plan.robot_id, covered, plan.route[covered - 1]};
}

// The small mission, planned by the geodesic Voronoi planner, and a view of it.
struct Fleet {
  Fleet(const Fleet&) = delete;  // the view points into `mission`
  Fleet() : mission(smallMission()), hash(config::missionHash(mission)), view(mission, hash) {
    plan::Problem problem{&mission.grid, {}, 1};
    for (const auto& r : mission.robots) problem.starts.push_back(mission.grid.id(r.cell));
    partition = plan::VoronoiPlanner().plan(problem);
    for (int k = 0; k < kRobots; ++k) plans.push_back(makePlan(k, partition.subareas[static_cast<std::size_t>(k)].cells));
  }
  agent::Plan makePlan(int k, const std::vector<map::CellId>& cells, std::uint32_t epoch = 0,
                       std::uint64_t digest = kDigest) const {
    return monitor::makePlan(mission, hash, k, cells, epoch, digest);
  }
  agent::Heartbeat beat(std::uint32_t id, std::uint64_t sequence, std::uint8_t state = hs::kExecuting,
                        std::uint64_t incarnation = 1) const {
    return {id, incarnation, sequence, state, hash, 0, 0};
  }
  void sendPlans() {
    for (const auto& p : plans) view.onPlan(p, now);
  }
  // Epoch 1's commit: robot 2 dead after driving `driven` mini-cells, robots 0 and 1 re-plan.
  agent::ReplanCommit robotTwoDied(std::uint32_t driven) const {
    agent::ReplanCommit commit;
    commit.mission_hash = hash;
    commit.epoch = 1;
    commit.coordinator_id = 0;
    commit.dead_ids = {2};
    commit.participant_ids = {0, 1};
    commit.execution = true;
    commit.cuts = {1, 1};
    commit.dead_progress = {driven};
    return commit;
  }
  void beatAll(std::uint64_t sequence) {
    for (std::uint32_t id = 0; id < kRobots; ++id) view.onHeartbeat(beat(id, sequence), now);
  }

  config::Mission mission;
  std::uint64_t hash;
  plan::Partition partition;
  std::vector<agent::Plan> plans;
  FleetView view;
  Clock::time_point now{};
};

// The union of every robot's driven prefix, counted the slow way.
int unionOfPrefixes(const FleetView& view) {
  std::set<std::pair<int, int>> driven;
  for (const auto& r : view.robots()) {
    for (std::uint32_t k = 0; k < r.covered; ++k) driven.insert({r.plan.route[k].row, r.plan.route[k].col});
  }
  return static_cast<int>(driven.size());
}

// The report without the rejection counts: what a dropped message must leave as it was.
nlohmann::json reportWithoutRejections(const FleetView& view, Clock::time_point now) {
  nlohmann::json j = reportJson(view, now);
  j.erase("rejected");
  j.erase("rejected_total");
  return j;
}

TEST(FleetView, StartsWithEveryRobotOfTheMissionAndNothingElse) {
  Fleet f;
  const agent::CoverageState s = f.view.coverageState(f.now);
  EXPECT_EQ(s.mission_hash, f.hash);
  EXPECT_EQ(s.robot_ids, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(s.alive, std::vector<bool>(kRobots, false));
  EXPECT_EQ(s.state, std::vector<std::uint8_t>(kRobots, hs::kJoining));
  EXPECT_EQ(s.cells, std::vector<std::uint32_t>(kRobots, 0));
  EXPECT_EQ(s.mini_cells_covered, std::vector<std::uint32_t>(kRobots, 0));
  EXPECT_EQ(s.coverage_fraction, 0.0);
  EXPECT_EQ(s.ratio, 0.0);
  EXPECT_FALSE(s.replicas_agree);
  EXPECT_EQ(f.view.coverableMiniCells(), 4 * f.mission.grid.freeCount());
  EXPECT_FALSE(f.view.complete());
  EXPECT_FALSE(f.view.allFinished());
}

TEST(FleetView, CoverageGrowsWithProgressAndIsCompleteExactlyAtFullDriving) {
  Fleet f;
  f.sendPlans();
  std::vector<agent::Progress> steps;  // the robots driving in lockstep, one mini-cell at a time
  for (std::uint32_t s = 1;; ++s) {
    const std::size_t before = steps.size();
    for (const auto& p : f.plans) {
      if (s <= p.route.size()) steps.push_back(progressAt(p, s));
    }
    if (steps.size() == before) break;
  }
  ASSERT_EQ(static_cast<int>(steps.size()), f.view.coverableMiniCells());  // the partition covers every cell once
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_FALSE(f.view.complete()) << "after " << k << " steps";
    f.view.onProgress(steps[k], f.now);
    ASSERT_EQ(f.view.coveredMiniCells(), static_cast<int>(k + 1));
    ASSERT_EQ(f.view.coveredMiniCells(), unionOfPrefixes(f.view));
  }
  EXPECT_TRUE(f.view.complete());
  EXPECT_EQ(f.view.coverageFraction(), 1.0);
  EXPECT_EQ(f.view.coverageState(f.now).coverage_fraction, 1.0);
  EXPECT_TRUE(f.view.allFinished());
  EXPECT_EQ(f.view.rejectedTotal(), 0U);
}

// Two robots whose subareas are adjacent, so that one of them can be given both.
std::pair<int, int> adjacentPair(const Fleet& f) {
  for (int a = 0; a < kRobots; ++a) {
    for (int b = 0; b < kRobots; ++b) {
      if (a == b) continue;
      std::vector<map::CellId> both = f.partition.subareas[static_cast<std::size_t>(a)].cells;
      const auto& cb = f.partition.subareas[static_cast<std::size_t>(b)].cells;
      both.insert(both.end(), cb.begin(), cb.end());
      std::sort(both.begin(), both.end());
      try {
        route::buildStcRoute(f.mission.grid, both, f.mission.grid.id(f.mission.robots[static_cast<std::size_t>(b)].cell));
        return {a, b};
      } catch (const std::invalid_argument&) {
      }
    }
  }
  return {-1, -1};
}

TEST(FleetView, AMiniCellDrivenByTwoRobotsCountsOnce) {
  Fleet f;
  const auto [a, b] = adjacentPair(f);
  ASSERT_GE(a, 0) << "no two subareas touch";
  // Robot b's plan also holds all of robot a's subarea.
  plan::Partition overlapping = f.partition;
  auto& cells = overlapping.subareas[static_cast<std::size_t>(b)].cells;
  const auto& ca = f.partition.subareas[static_cast<std::size_t>(a)].cells;
  cells.insert(cells.end(), ca.begin(), ca.end());
  std::sort(cells.begin(), cells.end());
  f.plans[static_cast<std::size_t>(b)] = f.makePlan(b, cells);
  f.sendPlans();
  const plan::Metrics metrics = plan::computeMetrics(f.mission.grid, overlapping);
  EXPECT_EQ(f.view.overlap(), metrics.overlap_cells);
  EXPECT_EQ(f.view.overlap(), static_cast<int>(ca.size()));
  EXPECT_DOUBLE_EQ(f.view.ratio(), metrics.ratio);

  for (const int k : {a, b}) {
    const agent::Plan& p = f.plans[static_cast<std::size_t>(k)];
    for (std::uint32_t s = 1; s <= p.route.size(); ++s) {
      f.view.onProgress(progressAt(p, s), f.now);
      ASSERT_EQ(f.view.coveredMiniCells(), unionOfPrefixes(f.view));
    }
  }
  EXPECT_EQ(f.view.coveredMiniCells(), 4 * static_cast<int>(cells.size()));  // a's cells once, not twice
  EXPECT_EQ(f.view.driveCount(map::MiniCell{f.plans[static_cast<std::size_t>(a)].route[0].row,
                                            f.plans[static_cast<std::size_t>(a)].route[0].col}),
            2);
}

TEST(FleetView, OverlapAndRatioMatchTheMetricsOfTheSamePartition) {
  Fleet f;
  for (int k = 0; k < kRobots - 1; ++k) f.view.onPlan(f.plans[static_cast<std::size_t>(k)], f.now);
  EXPECT_EQ(f.view.ratio(), 0.0) << "not every robot has a plan yet";
  f.view.onPlan(f.plans.back(), f.now);
  const plan::Metrics metrics = plan::computeMetrics(f.mission.grid, f.partition);
  EXPECT_EQ(f.view.overlap(), metrics.overlap_cells);
  EXPECT_EQ(f.view.overlap(), 0);
  EXPECT_DOUBLE_EQ(f.view.ratio(), metrics.ratio);
  const agent::CoverageState s = f.view.coverageState(f.now);
  EXPECT_DOUBLE_EQ(s.ratio, metrics.ratio);
  EXPECT_EQ(s.overlap, 0U);
  for (int k = 0; k < kRobots; ++k) {
    EXPECT_EQ(s.cells[static_cast<std::size_t>(k)], f.partition.subareas[static_cast<std::size_t>(k)].cells.size());
  }
}

TEST(FleetView, ReplicasAgreeWhenEveryRobotHasAPlanAndPlansOfOneEpochShareADigest) {
  Fleet f;
  for (int k = 0; k < kRobots - 1; ++k) f.view.onPlan(f.plans[static_cast<std::size_t>(k)], f.now);
  EXPECT_FALSE(f.view.replicasAgree()) << "robot 3 has no plan";
  f.view.onPlan(f.plans.back(), f.now);
  EXPECT_TRUE(f.view.replicasAgree());
  EXPECT_TRUE(f.view.coverageState(f.now).replicas_agree);

  Fleet g;
  g.plans[2].replica_digest = kDigest + 1;
  g.sendPlans();
  EXPECT_FALSE(g.view.replicasAgree()) << "robot 2's digest differs";

  // A re-planning epoch among robots 0 and 1: plans are compared within an epoch (robots that
  // did not take part keep their epoch-0 plans).
  f.view.onPlan(f.makePlan(0, f.partition.subareas[0].cells, 1, kDigest + 5), f.now);
  EXPECT_EQ(f.view.epoch(), 1U);
  EXPECT_TRUE(f.view.replicasAgree());
  f.view.onPlan(f.makePlan(1, f.partition.subareas[1].cells, 1, kDigest + 6), f.now);
  EXPECT_FALSE(f.view.replicasAgree()) << "robots 0 and 1 planned epoch 1 on different replicas";
  EXPECT_EQ(f.view.coverageState(f.now).epoch, 1U);
}

TEST(FleetView, ARobotIsDeadAfterDeadAfterMsWithoutHeartbeats) {
  Fleet f;
  const milliseconds dead_after(f.mission.timing.dead_after_ms);
  f.view.onHeartbeat(f.beat(0, 0), f.now);
  f.view.onHeartbeat(f.beat(1, 0, hs::kLeaving), f.now);
  const RobotView& r0 = f.view.robots()[0];
  EXPECT_TRUE(f.view.alive(r0, f.now + dead_after - milliseconds(1)));
  EXPECT_FALSE(f.view.alive(r0, f.now + dead_after));
  const agent::CoverageState live = f.view.coverageState(f.now + dead_after - milliseconds(1));
  EXPECT_EQ(live.alive, (std::vector<bool>{true, true, false, false}));
  EXPECT_EQ(live.state, (std::vector<std::uint8_t>{hs::kExecuting, hs::kLeaving, hs::kJoining, hs::kJoining}));
  const agent::CoverageState silent = f.view.coverageState(f.now + dead_after);
  EXPECT_EQ(silent.alive, std::vector<bool>(kRobots, false));
  // Silent without saying it leaves: declared dead; one that said it was leaving stays leaving.
  EXPECT_EQ(silent.state, (std::vector<std::uint8_t>{hs::kDeadDeclared, hs::kLeaving, hs::kJoining, hs::kJoining}));
  // A later heartbeat brings it back.
  f.view.onHeartbeat(f.beat(0, 1), f.now + dead_after);
  EXPECT_TRUE(f.view.alive(r0, f.now + dead_after));
  EXPECT_EQ(f.view.aliveCount(f.now + dead_after), 1);
}

TEST(FleetView, HeartbeatsRecordRestartsAndIgnoreOlderOnes) {
  Fleet f;
  const Clock::time_point t1 = f.now + milliseconds(100);
  f.view.onHeartbeat(f.beat(2, 5, hs::kExecuting, 11), t1);
  f.view.onHeartbeat(f.beat(2, 3, hs::kPlanning, 11), t1 + milliseconds(100));  // overtaken
  const RobotView& r = f.view.robots()[2];
  EXPECT_EQ(r.state, hs::kExecuting);
  EXPECT_EQ(r.last_heard, t1);
  EXPECT_EQ(r.restarts, 0);

  f.view.onHeartbeat(f.beat(2, 0, hs::kJoining, 12), t1 + milliseconds(200));  // restarted
  EXPECT_EQ(r.incarnation, 12U);
  EXPECT_EQ(r.restarts, 1);
  EXPECT_EQ(r.state, hs::kJoining);
  f.view.onHeartbeat(f.beat(2, 6, hs::kExecuting, 11), t1 + milliseconds(300));  // late, from before it
  EXPECT_EQ(r.incarnation, 12U);
  EXPECT_EQ(r.restarts, 1);
  EXPECT_EQ(r.state, hs::kJoining);
  f.view.onHeartbeat(f.beat(2, 1, hs::kPlanning, 12), t1 + milliseconds(300));
  EXPECT_EQ(r.state, hs::kPlanning);
  EXPECT_EQ(f.view.restarts(), 1);
  EXPECT_EQ(reportJson(f.view, t1)["restarts"], 1);
  EXPECT_EQ(f.view.rejectedTotal(), 0U);
}

// A robot whose loop is busy for longer than the dead-peer timeout (a long post-pass) repeats its
// last beat from another thread (DdsNode::keepBeating): the monitor keeps it alive, as its peers
// do, and takes nothing else from the repeat.
TEST(FleetView, ARepeatedHeartbeatKeepsABusyRobotAlive) {
  Fleet f;
  const milliseconds dead_after(f.mission.timing.dead_after_ms);
  f.view.onHeartbeat(f.beat(1, 7, hs::kPlanning, 11), f.now);
  for (int k = 1; k <= 3; ++k) f.view.onHeartbeat(f.beat(1, 7, hs::kPlanning, 11), f.now + k * dead_after / 2);
  const RobotView& r = f.view.robots()[1];
  EXPECT_TRUE(f.view.alive(r, f.now + 2 * dead_after - milliseconds(1)));
  EXPECT_EQ(r.last_heard, f.now + 3 * dead_after / 2);
  EXPECT_EQ(r.state, hs::kPlanning);
  // A repeat that says another state is not the beacon's: the state stays what beat 7 said.
  f.view.onHeartbeat(f.beat(1, 7, hs::kExecuting, 11), f.now + 2 * dead_after);
  EXPECT_EQ(r.state, hs::kPlanning);
  EXPECT_EQ(f.view.restarts(), 0);
  EXPECT_EQ(f.view.rejectedTotal(), 0U);
}

// Robots 0 and 1 at epoch 0, robot 2 at epoch 1, robot 3 without a plan; robot 0 has driven 5.
void prepareForBadMessages(Fleet& f) {
  for (int k = 0; k < 2; ++k) f.view.onPlan(f.plans[static_cast<std::size_t>(k)], f.now);
  f.view.onPlan(f.makePlan(2, f.partition.subareas[2].cells, 1), f.now);
  f.view.onProgress(progressAt(f.plans[0], 5), f.now);
  f.beatAll(0);
}

using Send = std::function<void(FleetView&, Clock::time_point)>;
Send plan(agent::Plan p) {
  return [p](FleetView& v, Clock::time_point now) { v.onPlan(p, now); };
}
Send progress(agent::Progress p) {
  return [p](FleetView& v, Clock::time_point now) { v.onProgress(p, now); };
}
Send heartbeat(agent::Heartbeat h) {
  return [h](FleetView& v, Clock::time_point now) { v.onHeartbeat(h, now); };
}

// Sends `bad` to a freshly prepared view, twice: both are counted under `reason` and change
// nothing else; the first is logged once, with `needle` in its line.
testing::AssertionResult rejectedUnchanged(MonitorRejection reason, const Send& bad, const std::string& needle) {
  Fleet f;
  std::vector<std::string> lines;
  f.view.setLogSink([&](std::string_view line) { lines.emplace_back(line); });
  prepareForBadMessages(f);
  if (f.view.rejectedTotal() != 0) return testing::AssertionFailure() << "the preparation was rejected";
  const agent::CoverageState state = f.view.coverageState(f.now);
  const nlohmann::json report = reportWithoutRejections(f.view, f.now);
  for (std::uint64_t n = 1; n <= 2; ++n) {
    bad(f.view, f.now);
    if (f.view.rejected(reason) != n || f.view.rejectedTotal() != n) {
      return testing::AssertionFailure() << "message " << n << ": " << f.view.rejected(reason) << " rejected as "
                                         << toString(reason) << ", " << f.view.rejectedTotal() << " in all";
    }
    if (!(f.view.coverageState(f.now) == state)) return testing::AssertionFailure() << "coverageState changed";
    if (reportWithoutRejections(f.view, f.now) != report) return testing::AssertionFailure() << "reportJson changed";
  }
  if (lines.size() != 1) return testing::AssertionFailure() << lines.size() << " lines logged, expected 1";
  const std::string head = "monitor: dropped (" + std::string(toString(reason)) + "): ";
  if (lines[0].rfind(head, 0) != 0 || lines[0].find(needle) == std::string::npos) {
    return testing::AssertionFailure() << "logged '" << lines[0] << "', expected '" << head << "...' holding '" << needle
                                       << "'";
  }
  return testing::AssertionSuccess();
}

TEST(FleetView, MessagesFromStrangersAreRejected) {
  const Fleet t;
  agent::Plan p3 = t.plans[3];
  p3.robot_id = 9;
  agent::Progress p0 = progressAt(t.plans[0], 6);
  p0.robot_id = 9;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::unknown_robot, heartbeat(t.beat(9, 1)),
                                "heartbeat from robot 9: not a robot of small-mission.yaml"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::unknown_robot, plan(p3), "plan from robot 9: not a robot of"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::unknown_robot, progress(p0), "progress from robot 9: not a robot of"));
  const std::string hashes = "mission hash " + std::to_string(t.hash + 1) + ", expected " + std::to_string(t.hash);
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::other_mission,
                                heartbeat(agent::Heartbeat{0, 1, 1, hs::kExecuting, t.hash + 1, 0, 0}),
                                "heartbeat from robot 0: " + hashes));
  p3 = t.plans[3];
  p3.mission_hash = t.hash + 1;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::other_mission, plan(p3), "plan from robot 3: " + hashes));
  p0 = progressAt(t.plans[0], 6);
  p0.mission_hash = t.hash + 1;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::other_mission, progress(p0), "progress from robot 0: " + hashes));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_heartbeat, heartbeat(t.beat(1, 1, hs::kDeadDeclared)),
                                "heartbeat from robot 1: state 5, expected 0..4"));
}

TEST(FleetView, PlansThatBreakARuleAreRejected) {
  const Fleet t;
  const map::CellGrid& grid = t.mission.grid;
  const agent::Plan& good = t.plans[3];  // robot 3's plan, not yet sent: each case breaks one rule
  const auto broken = [&](auto&& change) {
    agent::Plan p = good;
    change(p);
    return plan(p);
  };
  const std::string from = "plan from robot 3 epoch 0: ";
  const std::size_t last = good.subarea_cells.size() - 1;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([&](agent::Plan& p) { p.subarea_cells[last] = 64; }),
                                from + "subarea_cells[" + std::to_string(last) + "] = 64: not a cell of the grid (0..63)"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([](agent::Plan& p) { p.subarea_cells[0] = -1; }),
                                from + "subarea_cells[0] = -1: not a cell of the grid"));
  map::CellId blocked = 0;
  while (blocked < grid.size() && grid.isFree(blocked)) ++blocked;
  ASSERT_LT(blocked, grid.size()) << "the terrain has no obstacle";
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([&](agent::Plan& p) { p.subarea_cells[0] = blocked; }),
                                from + "subarea_cells[0] = " + std::to_string(blocked) + ": a blocked cell"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan,
                                broken([](agent::Plan& p) { std::swap(p.subarea_cells[0], p.subarea_cells[1]); }),
                                from + "subarea_cells[1] = " + std::to_string(good.subarea_cells[0]) +
                                    ": not above the cell before it (cells must ascend)"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan,
                                broken([](agent::Plan& p) { p.subarea_cells[1] = p.subarea_cells[0]; }),
                                "subarea_cells[1] = " + std::to_string(good.subarea_cells[0]) + ": not above"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([](agent::Plan& p) {
                                  p.subarea_cells.clear();
                                  p.route.clear();
                                }),
                                from + "empty subarea"));

  const std::size_t n = good.route.size();
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([](agent::Plan& p) { p.route.pop_back(); }),
                                from + "route of " + std::to_string(n - 1) + " mini-cells, expected 4 x " +
                                    std::to_string(n / 4) + " cells = " + std::to_string(n)));
  agent::Plan jump = good;
  std::swap(jump.route[1], jump.route[n / 2]);
  ASSERT_NE(std::abs(jump.route[1].row - jump.route[0].row) + std::abs(jump.route[1].col - jump.route[0].col), 1);
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, plan(jump), "): not a 4-neighbour of route[0]"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan,
                                broken([&](agent::Plan& p) { p.route.back() = t.plans[0].route[0]; }),
                                "route[" + std::to_string(n - 1) + "] = (" + std::to_string(t.plans[0].route[0].row) +
                                    ", " + std::to_string(t.plans[0].route[0].col) + "): outside the subarea"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([](agent::Plan& p) { p.route.back() = p.route.front(); }),
                                "): visited twice"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, broken([](agent::Plan& p) { p.route.back().row = -1; }),
                                "): not a mini-cell of the grid"));
  // The closed tour begun elsewhere: every step is fine, but it does not begin at the start.
  const auto cellOf = [](agent::MiniCell m) { return std::make_pair(m.row / 2, m.col / 2); };
  std::size_t away = 0;
  while (cellOf(good.route[away]) == cellOf(good.route[0])) ++away;
  agent::Plan rotated = good;
  std::rotate(rotated.route.begin(), rotated.route.begin() + static_cast<std::ptrdiff_t>(away), rotated.route.end());
  const map::Cell start = t.mission.robots[3].cell;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_plan, plan(rotated),
                                from + "route[0] = (" + std::to_string(rotated.route[0].row) + ", " +
                                    std::to_string(rotated.route[0].col) + "): not in the start cell (" +
                                    std::to_string(start.row) + ", " + std::to_string(start.col) + ")"));
}

TEST(FleetView, PlansAndProgressOfOtherEpochsAreRejected) {
  const Fleet t;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::stale_epoch, plan(t.plans[2]),
                                "plan from robot 2 epoch 0: its plan of epoch 1 is newer"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::stale_epoch, progress(progressAt(t.plans[2], 1)),
                                "progress from robot 2 epoch 0: its plan of epoch 1 is newer"));
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::conflicting_plan,
                                plan(t.makePlan(0, t.partition.subareas[0].cells, 0, kDigest + 1)),
                                "plan from robot 0 epoch 0: differs from the plan of that epoch already taken in"));
}

// Plans and progress travel on different topics: a progress that overtakes its plan is held
// (not counted as bad), and applied, checked, when the plan comes.
TEST(FleetView, ProgressThatOvertakesItsPlanIsAppliedWhenThePlanComes) {
  Fleet f;
  prepareForBadMessages(f);
  const agent::CoverageState before = f.view.coverageState(f.now);
  f.view.onProgress(progressAt(f.plans[3], 3), f.now);
  f.view.onProgress(progressAt(f.plans[3], 5), f.now);
  f.view.onProgress(progressAt(f.plans[3], 4), f.now);
  EXPECT_EQ(f.view.rejectedTotal(), 0U);
  EXPECT_TRUE(f.view.coverageState(f.now) == before);
  f.view.onPlan(f.plans[3], f.now);
  EXPECT_EQ(f.view.robots()[3].covered, 5U);
  EXPECT_EQ(f.view.rejectedTotal(), 0U);

  // A held progress that is wrong for the plan is rejected when the plan comes.
  Fleet g;
  prepareForBadMessages(g);
  agent::Progress beyond = progressAt(g.plans[3], 1);
  beyond.mini_cells_covered = static_cast<std::uint32_t>(g.plans[3].route.size()) + 1;
  g.view.onProgress(beyond, g.now);
  g.view.onPlan(g.plans[3], g.now);
  EXPECT_EQ(g.view.robots()[3].covered, 0U);
  EXPECT_EQ(g.view.rejected(MonitorRejection::bad_progress), 1U);
}

TEST(FleetView, ProgressOffItsRouteIsRejected) {
  const Fleet t;
  const agent::Plan& p = t.plans[0];
  const auto length = static_cast<std::uint32_t>(p.route.size());
  agent::Progress beyond = progressAt(p, length);
  beyond.mini_cells_covered = length + 1;
  const std::string from = "progress from robot 0 epoch 0: ";
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_progress, progress(beyond),
                                from + "mini_cells_covered " + std::to_string(length + 1) + ", expected 1.." +
                                    std::to_string(length) + " (the route's length)"));
  agent::Progress none = progressAt(p, 1);
  none.mini_cells_covered = 0;
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_progress, progress(none), from + "mini_cells_covered 0, expected 1.."));
  agent::Progress elsewhere = progressAt(p, 8);
  elsewhere.current = p.route[8];
  const auto str = [](agent::MiniCell m) { return "(" + std::to_string(m.row) + ", " + std::to_string(m.col) + ")"; };
  EXPECT_TRUE(rejectedUnchanged(MonitorRejection::bad_progress, progress(elsewhere),
                                from + "current " + str(p.route[8]) + ", but route[7] is " + str(p.route[7])));
}

TEST(FleetView, GoodMessagesStillGoInAfterBadOnes) {
  Fleet f;
  prepareForBadMessages(f);
  agent::Plan bad = f.plans[3];
  bad.route.pop_back();
  f.view.onPlan(bad, f.now);
  agent::Progress off = progressAt(f.plans[0], 8);
  off.current = f.plans[0].route[8];
  f.view.onProgress(off, f.now);
  f.view.onPlan(f.plans[3], f.now);
  f.view.onProgress(progressAt(f.plans[3], 1), f.now);
  f.view.onProgress(progressAt(f.plans[0], 8), f.now);
  EXPECT_EQ(f.view.robots()[3].plan, f.plans[3]);
  EXPECT_EQ(f.view.robots()[3].covered, 1U);
  EXPECT_EQ(f.view.robots()[0].covered, 8U);
  EXPECT_EQ(f.view.rejectedTotal(), 2U);
  const nlohmann::json rejected = reportJson(f.view, f.now)["rejected"];
  EXPECT_EQ(rejected["bad_plan"], 1);
  EXPECT_EQ(rejected["bad_progress"], 1);
}

// A re-planned route replaces the robot's plan; what it drove before stays covered.
TEST(FleetView, ANewerEpochReplacesThePlanKeepsWhatWasDrivenAndAnOlderOneIsDropped) {
  Fleet f;
  f.sendPlans();
  f.view.onProgress(progressAt(f.plans[0], 8), f.now);
  f.view.onProgress(progressAt(f.plans[1], 4), f.now);
  EXPECT_EQ(f.view.coveredMiniCells(), 12);
  f.view.onPlan(f.plans[0], f.now);  // re-delivered: nothing changes
  EXPECT_EQ(f.view.robots()[0].covered, 8U);
  EXPECT_EQ(f.view.rejectedTotal(), 0U);

  const agent::Plan newer = f.makePlan(0, f.partition.subareas[0].cells, 1, kDigest + 7);
  ASSERT_EQ(newer.route, f.plans[0].route);  // the same cells and start: the same route
  f.view.onPlan(newer, f.now);
  EXPECT_EQ(f.view.robots()[0].plan, newer);
  EXPECT_EQ(f.view.robots()[0].covered, 0U);
  EXPECT_EQ(f.view.coveredMiniCells(), 12);

  f.view.onPlan(f.plans[0], f.now);
  f.view.onProgress(progressAt(f.plans[0], 10), f.now);
  EXPECT_EQ(f.view.rejected(MonitorRejection::stale_epoch), 2U);
  EXPECT_EQ(f.view.robots()[0].plan, newer);
  EXPECT_EQ(f.view.coveredMiniCells(), 12);
  f.view.onProgress(progressAt(newer, 3), f.now);  // driven already
  EXPECT_EQ(f.view.coveredMiniCells(), 12);
  EXPECT_EQ(f.view.transitMiniCells(f.view.robots()[0]), 3);  // the new route over covered ground
  EXPECT_EQ(f.view.multiplyDrivenMiniCells(), 3);
  f.view.onProgress(progressAt(newer, 10), f.now);  // two new mini-cells
  EXPECT_EQ(f.view.coveredMiniCells(), 14);
  EXPECT_EQ(f.view.transitMiniCells(), 8);
  EXPECT_EQ(f.view.multiplyDrivenMiniCells(), 8);
}

TEST(FleetView, ProgressOvertakenByANewerOneIsIgnored) {
  Fleet f;
  f.sendPlans();
  f.view.onProgress(progressAt(f.plans[1], 10), f.now);
  f.view.onProgress(progressAt(f.plans[1], 5), f.now);
  f.view.onProgress(progressAt(f.plans[1], 10), f.now);
  EXPECT_EQ(f.view.robots()[1].covered, 10U);
  EXPECT_EQ(f.view.robots()[1].current, f.plans[1].route[9]);
  EXPECT_EQ(f.view.coveredMiniCells(), 10);
  EXPECT_EQ(f.view.rejectedTotal(), 0U);
  f.view.onProgress(progressAt(f.plans[1], 12), f.now);
  EXPECT_EQ(f.view.coveredMiniCells(), 12);
}

// The fleet with every robot heard, planned and halfway along its route (robot 3 at 0%).
void halfway(Fleet& f) {
  f.beatAll(0);
  f.sendPlans();
  for (int k = 0; k < kRobots - 1; ++k) {
    const agent::Plan& p = f.plans[static_cast<std::size_t>(k)];
    f.view.onProgress(progressAt(p, static_cast<std::uint32_t>(p.route.size() / 2)), f.now);
  }
}

TEST(TerminalView, FrameShowsTheMapAndALineWithProgressForEveryRobot) {
  Fleet f;
  halfway(f);
  const std::string frame = renderFrame(f.view, f.now, TerminalStyle{});
  EXPECT_EQ(frame.rfind("\x1b[H", 0), 0U);
  EXPECT_NE(frame.find("small-mission.yaml"), std::string::npos);
  EXPECT_NE(frame.find("replicas agree yes"), std::string::npos);
  EXPECT_NE(frame.find("\x1b[48;2;"), std::string::npos) << "robot colours";
  for (int k = 0; k < kRobots; ++k) {
    EXPECT_NE(frame.find("robot  " + std::to_string(k) + "  alive    executing"), std::string::npos) << k;
  }
  EXPECT_NE(frame.find("[#####.....]  50%"), std::string::npos);
  EXPECT_NE(frame.find("[..........]   0%"), std::string::npos);

  // Without colour: one plain line per map row, '#' obstacles, ids where the robots are.
  const std::string plain = renderFrame(f.view, f.now, TerminalStyle{100, 40, false});
  EXPECT_EQ(plain.find("\x1b[4"), std::string::npos);
  EXPECT_EQ(plain.find("\x1b[3"), std::string::npos);
  std::vector<std::string> lines;
  std::istringstream in(plain);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const map::CellGrid& grid = f.mission.grid;
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(grid.rows() + kRobots + 4));
  for (int row = 0; row < grid.rows(); ++row) {
    const std::string& line = lines[static_cast<std::size_t>(row + 2)];
    ASSERT_EQ(line.size(), static_cast<std::size_t>(grid.cols()) + 3) << line;  // + "\x1b[K"
    for (int col = 0; col < grid.cols(); ++col) {
      const char ch = line[static_cast<std::size_t>(col)];
      EXPECT_EQ(ch == '#', grid.blocked(grid.id(map::Cell{row, col}))) << row << "," << col;
    }
  }
  const agent::MiniCell at = f.view.robots()[1].current;
  EXPECT_EQ(lines[static_cast<std::size_t>(at.row / 2 + 2)][static_cast<std::size_t>(at.col / 2)], '1');
  const map::Cell start3 = f.mission.robots[3].cell;
  EXPECT_EQ(lines[static_cast<std::size_t>(start3.row + 2)][static_cast<std::size_t>(start3.col)], '3');
}

TEST(TerminalView, MapThatDoesNotFitIsLeftOut) {
  Fleet f;
  halfway(f);
  for (const TerminalStyle style : {TerminalStyle{7, 40, false}, TerminalStyle{100, 8 + kRobots + 3, false}}) {
    const std::string frame = renderFrame(f.view, f.now, style);
    EXPECT_EQ(std::count(frame.begin(), frame.end(), '\n'), kRobots + 2);
    for (int k = 0; k < kRobots; ++k) EXPECT_NE(frame.find("robot  " + std::to_string(k)), std::string::npos);
  }
  const std::string fits = renderFrame(f.view, f.now, TerminalStyle{8, 8 + kRobots + 4, false});
  EXPECT_EQ(std::count(fits.begin(), fits.end(), '\n'), 8 + kRobots + 3) << "exactly fits";
}

TEST(TerminalView, StatusLineIsOnePlainLine) {
  Fleet f;
  halfway(f);
  const std::string line = statusLine(f.view, f.now);
  EXPECT_EQ(line.find('\x1b'), std::string::npos);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(line.rfind("coverage ", 0), 0U) << line;
  EXPECT_NE(line.find("robots 4/4 alive  planned 4/4  overlap 0  ratio "), std::string::npos) << line;
  EXPECT_NE(line.find("replicas agree"), std::string::npos) << line;
  Fleet empty;
  EXPECT_EQ(statusLine(empty.view, empty.now),
            "coverage 0.0%  robots 0/4 alive  planned 0/4  overlap 0  ratio 0.00  replicas pending");
}

TEST(TerminalView, ProgressBarRoundsDown) {
  EXPECT_EQ(progressBar(45, 100), "[####......]  45%");
  EXPECT_EQ(progressBar(99, 100), "[#########.]  99%");
  EXPECT_EQ(progressBar(100, 100), "[##########] 100%");
  EXPECT_EQ(progressBar(0, 0), "[..........]   0%");
  EXPECT_EQ(baseThirtySix(7), '7');
  EXPECT_EQ(baseThirtySix(19), 'j');
}

TEST(Report, JsonHoldsEveryRobotAndTheFleetFigures) {
  Fleet f;
  halfway(f);
  const nlohmann::json j = reportJson(f.view, f.now);
  EXPECT_EQ(j["mission"], "small-mission.yaml");
  EXPECT_EQ(j["mission_hash"], f.hash);
  ASSERT_EQ(j["robots"].size(), static_cast<std::size_t>(kRobots));
  for (int k = 0; k < kRobots; ++k) {
    const nlohmann::json& r = j["robots"][static_cast<std::size_t>(k)];
    const agent::Plan& p = f.plans[static_cast<std::size_t>(k)];
    EXPECT_EQ(r["id"], k);
    EXPECT_EQ(r["alive"], true);
    EXPECT_EQ(r["state_name"], "executing");
    EXPECT_EQ(r["has_plan"], true);
    EXPECT_EQ(r["subarea_cells"], p.subarea_cells.size());
    EXPECT_EQ(r["route_length"], p.route.size());
    EXPECT_EQ(r["mini_cells_covered"], k < kRobots - 1 ? p.route.size() / 2 : 0);
  }
  EXPECT_TRUE(j["robots"][3]["current"].is_null());
  EXPECT_EQ(j["coverable_mini_cells"], f.view.coverableMiniCells());
  EXPECT_EQ(j["covered_mini_cells"], f.view.coveredMiniCells());
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["replicas_agree"], true);
  EXPECT_EQ(j["rejected"].size(), static_cast<std::size_t>(kMonitorRejectionKinds));
  EXPECT_EQ(j["rejected"]["bad_progress"], 0);
}

TEST(Report, SvgIsWellFormedWithOrWithoutEveryPlan) {
  Fleet f;
  halfway(f);
  const Fleet unplanned;
  for (const FleetView* view : std::initializer_list<const FleetView*>{&f.view, &unplanned.view}) {
    const std::string svg = reportSvg(*view);
    EXPECT_EQ(svg.rfind("<svg", 0), 0U);
    ASSERT_GE(svg.size(), 7U);
    EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  }
  // One route line for each robot that has driven (robots 0..2).
  const std::string svg = reportSvg(f.view);
  int lines = 0;
  for (auto at = svg.find("<polygon"); at != std::string::npos; at = svg.find("<polygon", at + 1)) ++lines;
  EXPECT_EQ(lines, kRobots - 1);
}

TEST(Report, WriteReportWritesTheJsonThePictureAndTheTimeline) {
  Fleet f;
  halfway(f);
  testing_support::TempDir tmp;
  const std::filesystem::path dir = tmp.path() / "runs" / "one";
  writeReport(f.view, f.now, dir);
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "report.json")), reportJson(f.view, f.now));
  EXPECT_EQ(slurp(dir / "report.svg"), reportSvg(f.view));
  EXPECT_EQ(slurp(dir / "timeline.svg"), timelineSvg(f.view, f.now));
}

}  // namespace
}  // namespace dodge::monitor

namespace dodge::monitor {
namespace {

// A commit declares robots dead: they stop counting as alive or unfinished, the detection and
// re-planning latencies are measured, and a dead robot heard again is shown as come back.
TEST(FleetView, ACommitDeclaresRobotsDeadAndTheReplanIsTimed) {
  Fleet f;
  f.sendPlans();
  f.beatAll(0);
  const agent::ReplanCommit commit = f.robotTwoDied(0);
  const auto declared = f.now + milliseconds(1200);
  f.view.onCommit(commit, declared);
  const RobotView& r2 = f.view.robots()[2];
  EXPECT_TRUE(r2.dead);
  EXPECT_NEAR(r2.detection_s, 1.2, 1e-9);
  EXPECT_FALSE(f.view.alive(r2, declared));
  EXPECT_EQ(f.view.coverageState(declared).state[2], hs::kDeadDeclared);
  ASSERT_EQ(f.view.replans().size(), 1U);
  EXPECT_FALSE(f.view.replans()[0].replan_s.has_value());
  f.view.onPlan(f.makePlan(0, f.partition.subareas[0].cells, 1), declared + milliseconds(100));
  EXPECT_FALSE(f.view.replans()[0].replan_s.has_value()) << "robot 1 has not re-planned yet";
  f.view.onPlan(f.makePlan(1, f.partition.subareas[1].cells, 1), declared + milliseconds(300));
  ASSERT_TRUE(f.view.replans()[0].replan_s.has_value());
  EXPECT_NEAR(*f.view.replans()[0].replan_s, 0.3, 1e-9);
  f.view.onCommit(commit, declared + milliseconds(400));  // re-delivered
  EXPECT_EQ(f.view.replans().size(), 1U);
  EXPECT_FALSE(r2.came_back);
  f.view.onHeartbeat(f.beat(2, 1), declared + milliseconds(500));
  EXPECT_TRUE(r2.came_back);
  EXPECT_FALSE(f.view.alive(r2, declared + milliseconds(500)));
  const nlohmann::json j = reportJson(f.view, declared + milliseconds(500));
  EXPECT_EQ(j["robots"][2]["dead"], true);
  EXPECT_EQ(j["robots"][2]["came_back"], true);
  EXPECT_EQ(j["replans"][0]["kind"], "execution");
  EXPECT_EQ(j["replans"][0]["dead"], nlohmann::json::array({2}));
}

// Robot 2 drives 8 mini-cells and dies; robots 0 and 1 re-plan, robot 0 taking all of robot 2's
// cells. Every output reads one verdict: the picture's title is its line, report.json carries it,
// and the picture draws robot 2 with only the cells it covered, not as overlap under robot 0.
TEST(Verdict, ADeathAndItsReplanGiveOneVerdictInEveryOutput) {
  Fleet f;
  f.sendPlans();
  f.beatAll(0);
  f.view.onProgress(progressAt(f.plans[2], 8), f.now + milliseconds(500));
  const agent::ReplanCommit commit = f.robotTwoDied(8);
  const auto declared = f.now + milliseconds(1200);
  f.view.onCommit(commit, declared);
  std::vector<map::CellId> taken = f.partition.subareas[0].cells;
  taken.insert(taken.end(), f.partition.subareas[2].cells.begin(), f.partition.subareas[2].cells.end());
  std::sort(taken.begin(), taken.end());
  const agent::Plan replanned = f.makePlan(0, taken, 1);
  f.view.onPlan(replanned, declared + milliseconds(100));
  f.view.onPlan(f.makePlan(1, f.partition.subareas[1].cells, 1), declared + milliseconds(100));
  EXPECT_EQ(verdictOf(f.view).state, Verdict::State::running);
  EXPECT_EQ(verdictOf(f.view).words.rfind("running: ", 0), 0U);
  const auto end = declared + milliseconds(2000);
  f.view.onProgress(progressAt(replanned, static_cast<std::uint32_t>(replanned.route.size())), end);
  const agent::Plan one = f.makePlan(1, f.partition.subareas[1].cells, 1);
  f.view.onProgress(progressAt(one, static_cast<std::uint32_t>(one.route.size())), end);
  f.view.onProgress(progressAt(f.plans[3], static_cast<std::uint32_t>(f.plans[3].route.size())), end);
  ASSERT_TRUE(f.view.complete());

  const Verdict v = verdictOf(f.view);
  EXPECT_EQ(v.state, Verdict::State::complete);
  EXPECT_EQ(v.words, "complete despite 1 death: robot 2 at 1.2 s, re-planned by 0 and 1");
  EXPECT_DOUBLE_EQ(v.planned_ratio, f.view.ratio());
  EXPECT_DOUBLE_EQ(v.final_ratio, static_cast<double>(replanned.route.size()) / (f.view.coverableMiniCells() / 4.0));
  // Robot 2 keeps the cells whose four mini-cells it drove; robot 0 drove them again.
  std::map<map::CellId, int> minis;
  for (int k = 0; k < 8; ++k) ++minis[f.mission.grid.id({f.plans[2].route[k].row / 2, f.plans[2].route[k].col / 2})];
  std::vector<map::CellId> covered;
  for (const auto& [cell, n] : minis) {
    if (n == 4) covered.push_back(cell);
  }
  EXPECT_EQ(v.final_assignment.subareas[2].cells, covered);
  EXPECT_EQ(v.overlap, static_cast<int>(covered.size()));

  const std::string svg = reportSvg(f.view);
  EXPECT_NE(svg.find(">" + verdictLine(v) + "</text>"), std::string::npos) << svg.substr(0, 600);
  EXPECT_NE(svg.find("robot 2: dead at 1.2 s, drove " + std::to_string(covered.size()) + " cells"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // robot 2's cells re-planned away
  const nlohmann::json j = reportJson(f.view, end);
  EXPECT_EQ(j["verdict"]["line"], verdictLine(v));
  EXPECT_EQ(j["verdict"]["deaths"][0]["replanned_by"], nlohmann::json::array({0, 1}));

  // The timeline: each event once, in the order it happened.
  std::vector<std::string> kinds;
  for (const auto& e : j["timeline"]["events"]) kinds.push_back(e["event"].get<std::string>() + " " + e["robot"].dump());
  EXPECT_EQ(kinds, (std::vector<std::string>{"planned 0", "planned 1", "planned 2", "planned 3", "heard 0", "heard 1",
                                             "heard 2", "heard 3", "re-plan committed 0", "declared dead 2",
                                             "new route 0", "new route 1", "finished 0", "finished 1", "finished 3"}));
  EXPECT_DOUBLE_EQ(j["timeline"]["events"][9]["t_s"].get<double>(), 1.2);
  // Robot 0 drove its whole new route; all its routes together, as the plot counts them.
  EXPECT_EQ(j["timeline"]["driven"]["0"].back()[1], replanned.route.size());
  EXPECT_EQ(j["timeline"]["driven"]["2"].back()[1], 8);
  const std::string timeline = timelineSvg(f.view, end);
  EXPECT_NE(timeline.find("re-plan epoch 1 committed by robot 0"), std::string::npos);
  EXPECT_NE(timeline.find("robot 2 declared dead"), std::string::npos);
  std::size_t plots = 0;
  for (auto at = timeline.find("<polyline"); at != std::string::npos; at = timeline.find("<polyline", at + 1)) ++plots;
  EXPECT_EQ(plots, static_cast<std::size_t>(kRobots));
}

// The browser view's state: the verdict's words, every robot with its final subarea, the grid,
// recent events, and no file path (the mission is named by its hash).
TEST(LiveState, SaysWhatTheVerdictSaysAndNamesNoFile) {
  Fleet f;
  f.sendPlans();
  f.beatAll(0);
  halfway(f);
  const nlohmann::json j = liveState(f.view, f.now);
  const Verdict v = verdictOf(f.view);
  EXPECT_EQ(j["verdict"]["words"], v.words);
  EXPECT_EQ(j["verdict"]["line"], verdictLine(v));
  ASSERT_EQ(j["robots"].size(), static_cast<std::size_t>(kRobots));
  for (int k = 0; k < kRobots; ++k) {
    EXPECT_EQ(j["robots"][k]["subarea"].get<std::vector<map::CellId>>(), v.final_assignment.subareas[static_cast<std::size_t>(k)].cells);
    EXPECT_EQ(j["robots"][k]["covered"], f.view.robots()[static_cast<std::size_t>(k)].covered);
  }
  EXPECT_EQ(j["grid"]["blocked"].get<std::string>().size(), static_cast<std::size_t>(f.mission.grid.size()));
  EXPECT_FALSE(j["events"].empty());
  EXPECT_EQ(j.dump().find(f.mission.source), std::string::npos) << "the mission's file path is in the page's state";
  EXPECT_EQ(j["mission_hash"].get<std::string>().size(), 16U);
}

// Every robot done or dead and mini-cells left: the verdict says how many, the picture marks them.
TEST(Verdict, AFleetThatStoppedShortIsIncompleteAndThePictureShowsWhere) {
  Fleet f;
  f.sendPlans();
  for (std::uint32_t id = 0; id < kRobots; ++id) f.view.onHeartbeat(f.beat(id, 0, hs::kDone), f.now);
  f.view.onProgress(progressAt(f.plans[0], 4), f.now);
  const Verdict v = verdictOf(f.view);
  EXPECT_EQ(v.state, Verdict::State::incomplete);
  EXPECT_EQ(v.words, "incomplete: " + std::to_string(f.view.coverableMiniCells() - 4) + " of " +
                         std::to_string(f.view.coverableMiniCells()) + " mini-cells not driven");
  const std::string svg = reportSvg(f.view);
  EXPECT_NE(svg.find("#e31a1c"), std::string::npos);
  EXPECT_NE(svg.find("not driven"), std::string::npos);
}

}  // namespace
}  // namespace dodge::monitor
