#include "dodge/agent/robot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/agent/executor.hpp"
#include "dodge/agent/memory_transport.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/plan/balance.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::agent {
namespace {

using namespace std::chrono_literals;

// configs/missions/terrain-8.yaml (20x20 cells) with its first 4 robots only: a quick mission.
config::Mission quickMission(double speed = 200) {
  config::Mission m = config::loadMission(std::filesystem::path(DODGE_CONFIGS_DIR) / "missions" / "terrain-8.yaml");
  m.robots.resize(4);
  m.execution.speed_cells_per_s = speed;
  return m;
}

// What a monitor would receive: every message the robots publish.
struct Observer {
  std::map<std::uint32_t, Plan> plans;
  std::map<std::uint32_t, std::vector<Progress>> progress;
  std::map<std::uint32_t, Heartbeat> last_beat;
  void take(const Message& message) {
    if (const auto* p = std::get_if<Plan>(&message)) {
      EXPECT_EQ(plans.count(p->robot_id), 0U) << "robot " << p->robot_id << " published its plan twice";
      plans[p->robot_id] = *p;
    } else if (const auto* g = std::get_if<Progress>(&message)) {
      progress[g->robot_id].push_back(*g);
    } else if (const auto* h = std::get_if<Heartbeat>(&message)) {
      last_beat[h->robot_id] = *h;
    }
  }
};

// Four robots and an observer on one bus (endpoints 0..3 and 4), reordered and duplicated.
struct Fleet {
  explicit Fleet(config::Mission m) : mission(std::move(m)), hash(config::missionHash(mission)), bus(5, {3, true, 0.1}) {
    for (int k = 0; k < 4; ++k) {
      robots.push_back(std::make_unique<Robot>(mission, hash, mission.robots[static_cast<std::size_t>(k)].id, 50 + k,
                                               std::make_unique<FirstCandidateChooser>(), bus.endpoint(k)));
      bus.attach(k, *robots.back());
    }
    bus.attach(4, [this](const Message& message, Clock::time_point) { observer.take(message); });
  }
  // 10 ms steps until every robot has finished and knows the fleet has settled, or `steps` ran
  // out.
  void run(int steps) {
    for (int s = 0; s < steps; ++s) {
      now += 10ms;
      for (auto& r : robots) r->tick(now);
      bus.deliverAll(now);
      bool all = true;
      for (auto& r : robots) all = all && r->phase() == RobotPhase::finished && r->fleetSettled(now);
      if (all) return;
    }
  }
  config::Mission mission;
  std::uint64_t hash;
  MemoryBus bus;
  std::vector<std::unique_ptr<Robot>> robots;
  Observer observer;
  Clock::time_point now{};
};

// The post-passes after the last round: trimmed and balanced (the default), trimmed only, and
// neither (the subareas as chosen).
struct PostPassCase {
  const char* name;
  bool keep_overlap;
  bool balance;
};
void PrintTo(const PostPassCase& c, std::ostream* os) { *os << c.name; }
class RobotPlans : public testing::TestWithParam<PostPassCase> {};

TEST_P(RobotPlans, AFleetPlansDrivesItsRoutesAndCoversEveryMiniCell) {
  config::Mission mission = quickMission();
  mission.planning.post_pass = plan::PostPass{!GetParam().keep_overlap, GetParam().balance};
  Fleet f(mission);
  f.run(20000);
  std::set<std::pair<int, int>> driven;
  std::size_t planned_cells = 0;
  std::size_t claimed_cells = 0;
  for (const auto& r : f.robots) {
    ASSERT_EQ(r->phase(), RobotPhase::finished) << "robot " << r->protocol().myId();
    const Executor& ex = *r->executor();
    const auto id = static_cast<std::uint32_t>(r->protocol().myId());
    // The plan is the robot's cells of the replica after the mission's post-passes; its digest
    // is the replica's.
    const policy::CoverageEnv& replica = r->protocol().replica();
    plan::Partition expected = replica.partition();
    plan::runPostPass(replica.grid(), r->protocol().problem().starts, expected,
                      plan::PostPass{!GetParam().keep_overlap, GetParam().balance});
    EXPECT_EQ(ex.plan().subarea_cells, expected.subareas[static_cast<std::size_t>(r->protocol().myIndex())].cells);
    planned_cells += ex.plan().subarea_cells.size();
    claimed_cells += replica.chosen(r->protocol().myIndex()).size();
    EXPECT_EQ(ex.plan().route.size(), 4 * ex.plan().subarea_cells.size());
    EXPECT_EQ(ex.plan().replica_digest, f.robots[0]->protocol().digest());
    ASSERT_EQ(f.observer.plans.count(id), 1U);
    EXPECT_EQ(f.observer.plans[id], ex.plan());
    // Progress says where the robot is and reaches the route's end (the bus reorders and
    // duplicates, so the order seen here is not the order sent).
    const auto& steps = f.observer.progress[id];
    ASSERT_FALSE(steps.empty());
    std::uint32_t furthest = 0;
    for (const Progress& p : steps) {
      ASSERT_GE(p.mini_cells_covered, 1U);
      EXPECT_EQ(p.current, ex.plan().route[p.mini_cells_covered - 1]);
      furthest = std::max(furthest, p.mini_cells_covered);
    }
    EXPECT_EQ(furthest, ex.plan().route.size());
    // Its heartbeats say it is done, with the whole route covered.
    EXPECT_EQ(f.observer.last_beat[id].state, heartbeat_state::kDone);
    EXPECT_EQ(f.observer.last_beat[id].mini_cells_covered, ex.plan().route.size());
    for (const auto& m : ex.plan().route) driven.insert({m.row, m.col});
    EXPECT_TRUE(r->fleetSettled(f.now));
  }
  EXPECT_EQ(driven.size(), static_cast<std::size_t>(4 * f.mission.grid.freeCount()));
  // The first-candidate chooser claims cells twice on this mission: trimming drops some.
  if (GetParam().keep_overlap) {
    EXPECT_EQ(planned_cells, claimed_cells);
  } else {
    EXPECT_LT(planned_cells, claimed_cells);
  }
}

INSTANTIATE_TEST_SUITE_P(PostPass, RobotPlans,
                         testing::Values(PostPassCase{"TrimmedAndBalanced", false, true}, PostPassCase{"Trimmed", false, false},
                                         PostPassCase{"AsChosen", true, false}),
                         [](const testing::TestParamInfo<PostPassCase>& p) { return p.param.name; });

TEST(Robot, ItWaitsForPeersStillDrivingAndNotForSilentOnes) {
  Fleet f(quickMission(20));
  // Run until one robot has finished while another is still driving.
  Robot* early = nullptr;
  for (int s = 0; s < 20000 && early == nullptr; ++s) {
    f.now += 10ms;
    for (auto& r : f.robots) r->tick(f.now);
    f.bus.deliverAll(f.now);
    bool driving = false;
    for (auto& r : f.robots) driving = driving || r->phase() == RobotPhase::executing;
    for (auto& r : f.robots) {
      if (driving && r->phase() == RobotPhase::finished) early = r.get();
    }
  }
  ASSERT_NE(early, nullptr) << "no robot finished while another was driving";
  EXPECT_FALSE(early->fleetSettled(f.now));
  // The others fall silent (no more ticks): after dead_after_ms it stops waiting.
  f.now += std::chrono::milliseconds(f.mission.timing.dead_after_ms + 10);
  EXPECT_TRUE(early->fleetSettled(f.now));
}

// A robot whose progress said its route was driven and that then falls silent left with its
// leaving beats lost (they are best effort): the fleet drops it without calling it silent, and
// nothing is re-planned.
TEST(Robot, APeerSilentAfterItsRouteIsDrivenHasLeftAndIsNotCalledSilent) {
  Fleet f(quickMission(20));
  std::vector<std::string> lines;
  f.robots[0]->setLogSink([&](std::string_view line) { lines.emplace_back(line); });
  const auto allFinished = [&] {
    for (auto& r : f.robots) {
      if (r->phase() != RobotPhase::finished) return false;
    }
    return true;
  };
  for (int s = 0; s < 20000 && !allFinished(); ++s) {
    f.now += 10ms;
    for (auto& r : f.robots) r->tick(f.now);
    f.bus.deliverAll(f.now);
  }
  ASSERT_TRUE(allFinished());
  // Robot index 1 stops without a word; the others go on beating for longer than the timeout.
  for (int s = 0; s < (f.mission.timing.dead_after_ms + 500) / 10; ++s) {
    f.now += 10ms;
    for (std::size_t k = 0; k < f.robots.size(); ++k) {
      if (k != 1) f.robots[k]->tick(f.now);
    }
    f.bus.deliverAll(f.now);
  }
  const std::string id = std::to_string(f.mission.robots[1].id);
  std::string log;
  for (const auto& l : lines) log += l + "\n";
  EXPECT_NE(log.find("robot " + id + " is out of the fleet (silent after its route was driven"), std::string::npos) << log;
  EXPECT_EQ(log.find("(silent)"), std::string::npos) << log;
  EXPECT_EQ(log.find("re-plan"), std::string::npos) << log;
}

TEST(RobotPhase, TransitionsApplyOnlyWhereTheyAreNamed) {
  using P = RobotPhase;
  using T = RobotTransition;
  EXPECT_EQ(nextPhase(P::joining, T::fleet_heard, false, false), P::planning);
  EXPECT_EQ(nextPhase(P::planning, T::fleet_heard, false, false), std::nullopt);
  EXPECT_EQ(nextPhase(P::joining, T::route_started, true, false), std::nullopt);
  EXPECT_EQ(nextPhase(P::planning, T::route_started, true, false), P::executing);
  EXPECT_EQ(nextPhase(P::replanning, T::route_started, true, true), P::finished);
  EXPECT_EQ(nextPhase(P::executing, T::route_driven, true, false), std::nullopt);
  EXPECT_EQ(nextPhase(P::executing, T::route_driven, true, true), P::finished);
  EXPECT_EQ(nextPhase(P::replanning, T::route_driven, true, true), std::nullopt) << "stopped: the commit decides";
  EXPECT_EQ(nextPhase(P::joining, T::replan, false, false), P::replanning);
  EXPECT_EQ(nextPhase(P::finished, T::replan, true, true), P::replanning);
  EXPECT_EQ(nextPhase(P::replanning, T::resumed, true, false), P::executing);
  EXPECT_EQ(nextPhase(P::replanning, T::resumed, true, true), P::finished);
  EXPECT_EQ(nextPhase(P::replanning, T::resumed, false, false), P::planning);
  EXPECT_EQ(nextPhase(P::executing, T::declared_dead, true, false), P::dead);
  for (const T t : {T::fleet_heard, T::route_started, T::route_driven, T::replan, T::resumed, T::declared_dead}) {
    EXPECT_EQ(nextPhase(P::dead, t, true, true), std::nullopt) << "dead stays dead: " << toString(t);
  }
}

TEST(Executor, DrivesAtTheMissionsSpeedFromTheStart) {
  const config::Mission mission = quickMission(20);
  std::vector<map::CellId> cells;
  for (map::CellId c = 0; c < mission.grid.size(); ++c) {
    if (mission.grid.isFree(c)) cells.push_back(c);
  }
  Executor ex(mission, 9, 0, mission.robots[0].id, cells,
              route::buildStcRoute(mission.grid, cells, mission.grid.id(mission.robots[0].cell)), 77);
  MemoryBus bus(2);
  std::vector<Progress> seen;
  bus.attach(1, [&](const Message& m, Clock::time_point) {
    if (const auto* p = std::get_if<Progress>(&m)) seen.push_back(*p);
  });
  const Clock::time_point t0{};
  EXPECT_EQ(ex.covered(), 0U);
  ex.start(bus.endpoint(0), t0);
  EXPECT_EQ(ex.covered(), 1U);
  EXPECT_EQ(ex.plan().route.front().row / 2, mission.robots[0].cell.row);
  EXPECT_EQ(ex.plan().route.front().col / 2, mission.robots[0].cell.col);
  ex.tick(bus.endpoint(0), t0 + 500ms);  // 20 mini-cells a second: 10 steps on
  EXPECT_EQ(ex.covered(), 11U);
  ex.tick(bus.endpoint(0), t0 + 520ms);  // not a whole step more: nothing new
  ex.tick(bus.endpoint(0), t0 + 10000s);
  EXPECT_TRUE(ex.finished());
  EXPECT_EQ(ex.covered(), ex.plan().route.size());
  bus.deliverAll(t0);
  ASSERT_EQ(seen.size(), 3U);
  EXPECT_EQ(seen[0].mini_cells_covered, 1U);
  EXPECT_EQ(seen[1].mini_cells_covered, 11U);
  EXPECT_EQ(seen[2].mini_cells_covered, ex.plan().route.size());
}

}  // namespace
}  // namespace dodge::agent
