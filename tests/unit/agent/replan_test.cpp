// Dead-peer detection and re-planning (replan.hpp), deterministically on the in-memory bus:
// hand-made cases, then a simulation over many seeds with random deaths (killed or stopped
// processes), lost heartbeats, delays, duplicates and reordering. Each seed asserts that every
// free mini-cell ends up driven by someone, that no survivor stalls, and that detection took at
// most the timeout plus one heartbeat period; a failing seed is printed to be replayed with
// --gtest_filter and DODGE_REPLAN_SEED.

#include "dodge/agent/replan.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dodge/agent/memory_transport.hpp"
#include "dodge/agent/robot.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/map/terrain.hpp"

namespace dodge::agent {
namespace {

using namespace std::chrono_literals;

constexpr auto kStep = 10ms;

// What a robot really drove: every Progress it published (before the network may lose it).
class Recording final : public Transport {
 public:
  explicit Recording(Transport& inner) : inner_(&inner) {}
  void publish(const Heartbeat& m) override { inner_->publish(m); }
  void publish(const NodeChoice& m) override { inner_->publish(m); }
  void publish(const ReplicaDigest& m) override { inner_->publish(m); }
  void publish(const Plan& m) override {
    routes[m.epoch] = m.route;
    inner_->publish(m);
  }
  void publish(const Progress& m) override {
    auto& steps = driven[m.epoch];
    steps = std::max(steps, m.mini_cells_covered);
    inner_->publish(m);
  }
  void publish(const ReplanAck& m) override { inner_->publish(m); }
  void publish(const ReplanCommit& m) override { inner_->publish(m); }
  std::map<std::uint32_t, std::vector<MiniCell>> routes;  // by epoch
  std::map<std::uint32_t, std::uint32_t> driven;          // by epoch: route steps done
 private:
  Transport* inner_;
};

config::Mission simMission(std::uint64_t seed, int robots, bool neighbours) {
  std::ostringstream yaml;
  yaml << "map:\n  terrain: {rows: 9, cols: 9, seed: " << seed << "}\nrobots:\n";
  const map::CellGrid grid = map::generateTerrain({9, 9, seed, 0}).grid;
  Rng rng(seed + 1000);
  const auto starts = map::drawStarts(grid, robots, rng);
  for (int k = 0; k < robots; ++k) {
    const map::Cell c = grid.cell(starts[static_cast<std::size_t>(k)]);
    yaml << "  - {id: " << 2 * k + 1 << ", start: {cell: [" << c.row << ", " << c.col << "]}}\n";
  }
  yaml << "timing: {heartbeat_period_ms: 50, dead_after_ms: 300, start_timeout_s: 10}\n"
       << "execution: {speed_cells_per_s: 60}\n"
       << "replan: {participants: " << (neighbours ? "neighbours" : "all") << "}\n";
  return config::parseMission(yaml.str(), "sim.yaml", std::filesystem::temp_directory_path());
}

struct Death {
  int robot = 0;             // mission index
  Clock::time_point at{};    // when it dies (or stops)
  bool stop_only = false;    // SIGSTOP: stopped for `stopped_for`, then goes on
  std::chrono::milliseconds stopped_for{0};
};

struct Sim {
  Sim(std::uint64_t seed, int robots, bool neighbours, BusOptions bus_options)
      : mission(simMission(seed, robots, neighbours)), hash(config::missionHash(mission)), bus(robots, bus_options) {
    for (int k = 0; k < robots; ++k) {
      recorders.push_back(std::make_unique<Recording>(bus.endpoint(k)));
      fleet.push_back(std::make_unique<Robot>(mission, hash, mission.robots[static_cast<std::size_t>(k)].id, 7 + k,
                                               std::make_unique<FirstCandidateChooser>(), *recorders.back()));
      bus.attach(k, *fleet.back());
      // DODGE_REPLAN_LOG=1 prints every robot's log lines with the simulated time.
      if (std::getenv("DODGE_REPLAN_LOG") != nullptr) {
        fleet.back()->setLogSink([this](std::string_view line) {
          std::printf("%8.3f %.*s\n", std::chrono::duration<double>(now.time_since_epoch()).count(),
                      static_cast<int>(line.size()), line.data());
        });
      }
    }
  }
  // Runs until every robot that is alive and not declared dead has finished and settled.
  bool run(const std::vector<Death>& deaths, Clock::time_point limit) {
    std::vector<std::uint8_t> dead(fleet.size(), 0);
    while (now < limit) {
      now += kStep;
      for (const Death& d : deaths) {
        const auto k = static_cast<std::size_t>(d.robot);
        if (!d.stop_only && !dead[k] && now >= d.at) {
          dead[k] = 1;
          bus.kill(d.robot, 0.5);
          killed_at[d.robot] = now;
        }
      }
      for (std::size_t k = 0; k < fleet.size(); ++k) {
        bool stopped = false;
        for (const Death& d : deaths) {
          stopped = stopped || (d.stop_only && static_cast<std::size_t>(d.robot) == k && now >= d.at &&
                                now < d.at + d.stopped_for);
        }
        bus.hold(static_cast<int>(k), stopped);
        if (!dead[k] && !stopped) fleet[k]->tick(now);
      }
      bus.deliverAll(now);
      bool all = true;
      for (std::size_t k = 0; k < fleet.size(); ++k) {
        if (dead[k] || fleet[k]->phase() == RobotPhase::dead) continue;
        all = all && fleet[k]->phase() == RobotPhase::finished && fleet[k]->fleetSettled(now);
      }
      if (all) return true;
    }
    return false;
  }
  // Free cells of the mission no robot drove all four mini-cells of.
  std::vector<map::CellId> uncovered() const {
    std::set<std::pair<int, int>> driven;
    for (const auto& r : recorders) {
      for (const auto& [epoch, steps] : r->driven) {
        const auto& route = r->routes.at(epoch);
        for (std::uint32_t s = 0; s < steps && s < route.size(); ++s) driven.insert({route[s].row, route[s].col});
      }
    }
    std::vector<map::CellId> missing;
    const map::CellGrid& g = mission.grid;
    for (map::CellId c = 0; c < g.size(); ++c) {
      if (!g.isFree(c)) continue;
      const map::Cell cell = g.cell(c);
      for (int m = 0; m < 4; ++m) {
        if (!driven.count({2 * cell.row + m / 2, 2 * cell.col + m % 2})) {
          missing.push_back(c);
          break;
        }
      }
    }
    return missing;
  }

  config::Mission mission;
  std::uint64_t hash;
  MemoryBus bus;
  std::vector<std::unique_ptr<Recording>> recorders;
  std::vector<std::unique_ptr<Robot>> fleet;
  std::map<int, Clock::time_point> killed_at;
  Clock::time_point now{};
};

std::string cellList(const std::vector<map::CellId>& cells) {
  std::string s;
  for (const auto c : cells) s += (s.empty() ? "" : " ") + std::to_string(c);
  return s;
}

TEST(Replan, ARobotKilledDuringPlanningLeavesNothingUncovered) {
  Sim sim(3, 4, false, {});
  // Robot 1 dies after a few rounds, before planning ends.
  ASSERT_TRUE(sim.run({{1, Clock::time_point{} + 150ms}}, Clock::time_point{} + 60s));
  EXPECT_TRUE(sim.uncovered().empty()) << cellList(sim.uncovered());
  for (std::size_t k = 0; k < 4; ++k) {
    if (k == 1) continue;
    EXPECT_EQ(sim.fleet[k]->committedEpoch(), 1U);
    EXPECT_EQ(sim.fleet[k]->deadRobots(), std::vector<int>{1});
  }
}

TEST(Replan, ARobotKilledWhileDrivingIsReplannedByItsNeighbours) {
  Sim sim(5, 4, true, {});
  ASSERT_TRUE(sim.run({{2, Clock::time_point{} + 1500ms}}, Clock::time_point{} + 60s));
  EXPECT_TRUE(sim.uncovered().empty()) << cellList(sim.uncovered());
  EXPECT_GE(sim.fleet[0]->committedEpoch(), 1U);
}

TEST(Replan, AStoppedRobotDeclaredDeadStopsWhenItComesBack) {
  Sim sim(7, 4, false, {});
  // Stopped while driving, for longer than the timeout.
  ASSERT_TRUE(sim.run({{3, Clock::time_point{} + 500ms, true, 1500ms}}, Clock::time_point{} + 60s));
  EXPECT_EQ(sim.fleet[3]->phase(), RobotPhase::dead);
  EXPECT_TRUE(sim.uncovered().empty()) << cellList(sim.uncovered());
}

// A process killed and started again at once (before its silence is noticed) is a new
// incarnation: the others declare it dead on its first heartbeat and re-plan without it; it
// reads its death in their messages and takes no cells.
TEST(Replan, ARestartedRobotIsDeclaredDeadAndTakesNoCells) {
  Sim sim(11, 4, false, {});
  std::unique_ptr<Robot> again;
  std::unique_ptr<Recording> again_out;
  bool restarted = false;
  while (sim.now < Clock::time_point{} + 60s) {
    sim.now += kStep;
    if (!restarted && sim.now >= Clock::time_point{} + 800ms) {
      restarted = true;
      sim.bus.kill(2, 0.0);
      sim.bus.restart(2);
      again_out = std::make_unique<Recording>(sim.bus.endpoint(2));
      again = std::make_unique<Robot>(sim.mission, sim.hash, sim.mission.robots[2].id, 999,
                                      std::make_unique<FirstCandidateChooser>(), *again_out);
      sim.bus.attach(2, *again);
      if (std::getenv("DODGE_REPLAN_LOG") != nullptr) {
        again->setLogSink([&sim](std::string_view line) {
          std::printf("%8.3f (again) %.*s\n", std::chrono::duration<double>(sim.now.time_since_epoch()).count(),
                      static_cast<int>(line.size()), line.data());
        });
      }
    }
    for (std::size_t k = 0; k < 4; ++k) {
      if (k == 2 && again) {
        again->tick(sim.now);
      } else {
        sim.fleet[k]->tick(sim.now);
      }
    }
    sim.bus.deliverAll(sim.now);
    bool done = again && again->phase() == RobotPhase::dead;
    for (std::size_t k = 0; k < 4; ++k) {
      if (k != 2) done = done && sim.fleet[k]->phase() == RobotPhase::finished && sim.fleet[k]->fleetSettled(sim.now);
    }
    if (done) break;
  }
  ASSERT_TRUE(again);
  EXPECT_EQ(again->phase(), RobotPhase::dead);
  EXPECT_TRUE(again_out->driven.empty()) << "the restarted robot drove";
  for (std::size_t k = 0; k < 4; ++k) {
    if (k == 2) continue;
    EXPECT_EQ(sim.fleet[k]->phase(), RobotPhase::finished) << "robot index " << k;
    EXPECT_EQ(sim.fleet[k]->deadRobots(), std::vector<int>{2});
  }
  EXPECT_TRUE(sim.uncovered().empty()) << cellList(sim.uncovered());
}

// Many seeds: 3 to 6 robots, one or two deaths (killed, or stopped longer than the timeout) at
// random times, lossy heartbeats, delays, duplicates, reordering.
TEST(Replan, RandomDeathsOverManySeedsLoseNoCellAndStallNobody) {
  int seeds = 500;
  std::uint64_t first = 1;
  if (const char* only = std::getenv("DODGE_REPLAN_SEED")) {
    first = std::strtoull(only, nullptr, 10);
    seeds = 1;
  }
  int replans = 0;
  for (std::uint64_t seed = first; seed < first + static_cast<std::uint64_t>(seeds); ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " (replay: DODGE_REPLAN_SEED=" + std::to_string(seed) + ")");
    Rng rng(seed);
    const int robots = 3 + static_cast<int>(rng.below(4));
    BusOptions options{seed, true, 0.05, 0.1, 3};
    Sim sim(seed, robots, rng.unit() < 0.5, options);
    std::vector<Death> deaths;
    const int count = 1 + static_cast<int>(rng.below(2));
    std::set<int> chosen;
    while (static_cast<int>(chosen.size()) < count) chosen.insert(static_cast<int>(rng.below(static_cast<std::uint64_t>(robots))));
    for (const int k : chosen) {
      Death d;
      d.robot = k;
      // After start-up (a robot missing at start-up is timing.start_timeout_s's business).
      d.at = Clock::time_point{} + std::chrono::milliseconds(100 + rng.below(3000));
      d.stop_only = rng.unit() < 0.25;
      d.stopped_for = std::chrono::milliseconds(400 + rng.below(1000));
      deaths.push_back(d);
    }
    const bool ended = sim.run(deaths, Clock::time_point{} + 120s);
    ASSERT_TRUE(ended) << "a survivor stalled";
    const auto missing = sim.uncovered();
    ASSERT_TRUE(missing.empty()) << "uncovered cells: " << cellList(missing);
    // Detection: at most the timeout plus one heartbeat period (and the bus's delay).
    const auto bound = std::chrono::milliseconds(sim.mission.timing.dead_after_ms + sim.mission.timing.heartbeat_period_ms) +
                       (options.max_delay + 2) * kStep;
    for (const auto& [k, at] : sim.killed_at) {
      for (std::size_t j = 0; j < sim.fleet.size(); ++j) {
        if (sim.killed_at.count(static_cast<int>(j)) || sim.fleet[j]->phase() == RobotPhase::dead) continue;
        const auto& declared = sim.fleet[j]->declaredAt();
        const auto it = declared.find(k);
        if (it == declared.end()) continue;  // it learned from a peer's dead set, or the robot had finished
        EXPECT_LE(it->second - at, bound) << "robot index " << j << " declared index " << k << " dead late";
      }
    }
    replans += sim.fleet[0]->committedEpoch() > 0 ? 1 : 0;
  }
  if (seeds > 1) {
    EXPECT_GT(replans, seeds / 4) << "too few seeds re-planned to test anything";
  }
}

}  // namespace
}  // namespace dodge::agent
