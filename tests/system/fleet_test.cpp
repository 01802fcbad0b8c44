// Whole fleets on localhost: dodge-monitor and N dodge-agent processes over real DDS (the
// loopback-only profile), each test on its own DDS domain so tests may run in parallel. Every
// process is a ChildProcess, killed and reaped when the test ends, whatever happened; a failing
// test prints every process's log.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "dds_domain.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/policy/dodge_planner.hpp"
#include "fleet.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using dodge::testing_support::ChildProcess;
using dodge::testing_support::expectCompleteMission;
using dodge::testing_support::Fleet;
using dodge::testing_support::routeLines;
using dodge::testing_support::singleProcessPlan;
using dodge::testing_support::testMission;
using dodge::testing_support::TempDir;
using namespace std::chrono_literals;

// Domains 1..99 for fleets (dds_smoke_test takes 100..199).
int domainId() {
  static const int id = dodge::testing_support::lockDdsDomain(1, 99);
  return id;
}

// The yard plans on 2 x 2 blocks (auto); each robot's route is that of the single-process
// learned planner's subarea on the same mission.
TEST(Fleet, FourRobotsOnTheYardCoverItAllWithIdenticalReplicas) {
  Fleet fleet(domainId());
  const dodge::config::Mission yard = testMission("yard-4.yaml");
  ASSERT_EQ(dodge::config::blockSize(yard), 2);
  const std::string mission = fleet.write("yard-4.yaml", yard);
  ChildProcess& monitor = fleet.monitor(mission, 40);
  std::vector<ChildProcess*> agents;
  for (int id = 0; id < 4; ++id) agents.push_back(&fleet.agent(mission, id));
  expectCompleteMission(fleet, monitor, agents, 4, 45s);
  const nlohmann::json report = fleet.report();
  EXPECT_EQ(report["rejected_total"], 0) << fleet.logs();

  const dodge::plan::Partition single = singleProcessPlan(yard);
  for (std::size_t k = 0; k < yard.robots.size(); ++k) {
    EXPECT_EQ(report["robots"][k]["route_length"].get<std::size_t>(), 4 * single.subareas[k].cells.size()) << "robot " << k;
  }
}

TEST(Fleet, EightRobotsOnATerrainCoverItAllWithIdenticalReplicas) {
  Fleet fleet(domainId());
  const std::string mission = fleet.write("terrain-8.yaml", testMission("terrain-8.yaml"));
  ChildProcess& monitor = fleet.monitor(mission, 40);
  std::vector<ChildProcess*> agents;
  for (int id = 0; id < 8; ++id) agents.push_back(&fleet.agent(mission, id));
  expectCompleteMission(fleet, monitor, agents, 8, 45s);
  EXPECT_EQ(fleet.report()["rejected_total"], 0) << fleet.logs();
}

TEST(Fleet, RobotsStartedInShuffledOrderAndLateStillComplete) {
  Fleet fleet(domainId());
  const std::string mission = fleet.write("yard-4.yaml", testMission("yard-4.yaml"));
  std::vector<ChildProcess*> agents;
  for (const int id : {3, 1}) agents.push_back(&fleet.agent(mission, id));
  ChildProcess& monitor = fleet.monitor(mission, 40);  // after some robots: it gets their history
  agents.push_back(&fleet.agent(mission, 0));
  std::this_thread::sleep_for(3s);  // the others wait for robot 2, beating
  for (ChildProcess* a : agents) ASSERT_FALSE(a->poll().has_value()) << "an agent ended early\n" << fleet.logs();
  agents.push_back(&fleet.agent(mission, 2));
  expectCompleteMission(fleet, monitor, agents, 4, 45s);
}

// The shipped depot floor as a user starts it: deploy/launch-local.sh 8 --mission
// configs/missions/depot-8.yaml. A SLAM-style map at 0.05 m per pixel, resampled for a 0.5 m
// tool and a 0.25 m radius, with free space no robot can reach: the fleet covers the reachable
// area, every daemon says what it left out, and each route is the single-process plan's.
TEST(Fleet, EightRobotsOnTheDepotFloorStartedByLaunchLocalCoverTheReachableArea) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  const fs::path build = fs::path(DODGE_AGENT_BIN).parent_path().parent_path();
  const fs::path mission_file = fs::path(DODGE_CONFIGS_DIR) / "missions" / "depot-8.yaml";
  ChildProcess launch({"/bin/bash", (fs::path(DODGE_CONFIGS_DIR).parent_path() / "deploy" / "launch-local.sh").string(),
                       "8", "--mission", mission_file.string(), "--domain", std::to_string(domainId()), "--out",
                       out.string(), "--speed", "400"},
                      dir.path() / "launch.log", {"DODGE_BUILD_DIR=" + build.string()});
  auto code = launch.waitFor(90s);
  if (!code) {
    launch.signal(SIGTERM);  // the script stops its daemons on TERM; SIGKILL would orphan them
    code = launch.waitFor(10s);
  }
  const auto logs = [&] {
    std::ostringstream all;
    all << launch.output();
    for (int id = 0; id < 8; ++id) {
      std::ifstream in(out / ("agent-" + std::to_string(id) + ".log"));
      all << "---- agent " << id << "\n" << in.rdbuf();
    }
    return all.str();
  };
  ASSERT_EQ(code, 0) << logs();
  std::ifstream in(out / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["complete"], true);
  EXPECT_EQ(report["coverage_fraction"], 1.0);
  EXPECT_EQ(report["replicas_agree"], true) << report.dump(1);
  ASSERT_EQ(report["robots"].size(), 8u);

  const dodge::config::Mission depot = dodge::config::loadMission(mission_file);
  ASSERT_FALSE(depot.unreachable.empty()) << "the depot is meant to hold free space no start reaches";
  for (int id = 0; id < 8; ++id) {
    std::ifstream agent_log(out / ("agent-" + std::to_string(id) + ".log"));
    std::ostringstream text;
    text << agent_log.rdbuf();
    EXPECT_NE(text.str().find("cannot be reached from any start: left out of the plan"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("peers' digests differing 0"), std::string::npos) << text.str();
  }
  const dodge::plan::Partition single = singleProcessPlan(depot);
  std::size_t cells = 0;
  for (std::size_t k = 0; k < depot.robots.size(); ++k) {
    cells += single.subareas[k].cells.size();
    EXPECT_EQ(report["robots"][k]["route_length"].get<std::size_t>(), 4 * single.subareas[k].cells.size())
        << "robot " << k;
    EXPECT_EQ(routeLines(out / ("route-" + std::to_string(depot.robots[k].id) + ".csv")),
              4 * static_cast<int>(single.subareas[k].cells.size()));
  }
  EXPECT_EQ(report["coverable_mini_cells"].get<std::size_t>(), 4 * cells);
}

TEST(Fleet, ARobotWithAnotherMissionIsRefusedAndTheFleetGoesOnWithoutIt) {
  Fleet fleet(domainId());
  const dodge::config::Mission ours = testMission("yard-4.yaml");
  dodge::config::Mission theirs = testMission("yard-4.yaml", 4);
  theirs.planning.seed = 99;  // any difference makes another mission hash
  const std::string mission = fleet.write("yard-4.yaml", ours);
  const std::string other = fleet.write("other.yaml", theirs);
  ChildProcess& monitor = fleet.monitor(mission, 50);
  std::vector<ChildProcess*> agents;
  for (int id = 0; id < 3; ++id) agents.push_back(&fleet.agent(mission, id));
  ChildProcess& stranger = fleet.agent(other, 3);

  // The stranger never joins: it waits for robots of its own mission until its start timeout.
  const auto code = stranger.waitFor(15s);
  ASSERT_TRUE(code.has_value()) << "the robot of the other mission did not give up\n" << fleet.logs();
  EXPECT_EQ(*code, 3) << stranger.output();
  EXPECT_NE(stranger.output().find("dropped (other mission)"), std::string::npos) << stranger.output();
  for (ChildProcess* a : agents) {
    ASSERT_FALSE(a->poll().has_value()) << "a robot of the mission ended\n" << fleet.logs();
    EXPECT_NE(a->output().find("dropped (other mission)"), std::string::npos) << a->output();
    EXPECT_EQ(a->output().find("planning"), std::string::npos) << "planning started without robot 3\n" << a->output();
  }

  // The right robot 3 arrives and the mission completes.
  agents.push_back(&fleet.agent(mission, 3));
  expectCompleteMission(fleet, monitor, agents, 4, 45s);
  EXPECT_GT(fleet.report()["rejected"]["other_mission"].get<int>(), 0);
}

// ---------------------------------------------------------------------------------------------
// Drills: robots killed (SIGKILL) or stopped (SIGSTOP) during planning or driving. Each asserts
// that every free cell ends up covered, that no survivor stalls (each exits 0), and that the
// monitor saw each death declared within the timeout plus one heartbeat period (plus the
// scheduling slack of a loaded 2-core machine).

// Waits until `process` has written `text`.
bool waitForLine(ChildProcess& process, const std::string& text, std::chrono::milliseconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < deadline) {
    if (process.output().find(text) != std::string::npos) return true;
    if (process.poll()) return false;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

dodge::config::Mission drillMission(const std::string& name, dodge::config::ReplanParticipants who, double speed,
                                    int block) {
  dodge::config::Mission m = testMission(name, 20, speed);
  m.timing.dead_after_ms = 600;
  m.replan.participants = who;
  m.planning.block = block;
  return m;
}

// Waits until robot `agent` has planned, then until it is about `fraction` along its route.
testing::AssertionResult waitAlongRoute(ChildProcess& agent, double fraction, double speed) {
  if (!waitForLine(agent, "route written", 30s)) return testing::AssertionFailure() << "it never planned";
  const std::string out = agent.output();
  const auto at = out.find("route of ");
  const int length = std::stoi(out.substr(at + 9));
  if (length / speed < 1.5) return testing::AssertionFailure() << "its route of " << length << " mini-cells is too short";
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(1000 * fraction * length / speed)));
  return testing::AssertionSuccess();
}

struct Drill {
  // The picture says what report.json says: its title is the verdict's line (words and figures),
  // the verdict is "complete despite" the deaths of `gone`, names each, and a picture whose
  // verdict has no overlap draws none.
  void expectOneVerdict(const nlohmann::json& report, const std::vector<std::size_t>& gone) {
    const nlohmann::json& verdict = report["verdict"];
    std::ifstream in(fleet.out() / "report.svg");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string svg = text.str();
    const std::string title_tag = "<text x=\"4\" y=\"19\" font-size=\"15\">";
    const auto at = svg.find(title_tag);
    ASSERT_NE(at, std::string::npos) << svg.substr(0, 400);
    const auto from = at + title_tag.size();
    const std::string title = svg.substr(from, svg.find("</text>", from) - from);
    EXPECT_EQ(title, verdict["line"].get<std::string>());
    EXPECT_EQ(verdict["state"], "complete");
    EXPECT_EQ(verdict["coverage_fraction"], report["coverage_fraction"]);
    EXPECT_DOUBLE_EQ(verdict["planned_ratio"].get<double>(), report["ratio"].get<double>());
    const std::string words = verdict["words"];
    EXPECT_EQ(words.rfind("complete despite " + std::to_string(gone.size()) + (gone.size() == 1 ? " death" : " deaths"), 0), 0U)
        << words;
    ASSERT_EQ(verdict["deaths"].size(), gone.size());
    for (const std::size_t k : gone) {
      EXPECT_NE(words.find("robot " + report["robots"][k]["id"].dump() + " at "), std::string::npos) << words;
    }
    // The timeline has each death and a committed re-plan, and its picture was written.
    for (const std::size_t k : gone) {
      bool seen = false;
      for (const auto& e : report["timeline"]["events"]) {
        seen = seen || (e["event"] == "declared dead" && e["robot"] == report["robots"][k]["id"]);
      }
      EXPECT_TRUE(seen) << "no death of robot index " << k << " in the timeline";
    }
    bool committed = false;
    for (const auto& e : report["timeline"]["events"]) committed = committed || e["event"] == "re-plan committed";
    EXPECT_TRUE(committed);
    EXPECT_TRUE(std::filesystem::is_regular_file(fleet.out() / "timeline.svg"));
    if (verdict["overlap"] == 0) {
      EXPECT_EQ(svg.find("url(#overlap)\"/>"), std::string::npos) << "the picture hatches overlap";
    }
  }

  Fleet fleet{domainId()};
  ChildProcess* monitor = nullptr;
  std::vector<ChildProcess*> agents;
  dodge::config::Mission mission;
  // block: planning.block (0: auto).
  Drill(const std::string& name, dodge::config::ReplanParticipants who, double speed, int block = 0)
      : mission(drillMission(name, who, speed, block)) {
    const std::string file = fleet.write(name, mission);
    monitor = &fleet.monitor(file, 50);
    for (std::size_t k = 0; k < mission.robots.size(); ++k) agents.push_back(&fleet.agent(file, mission.robots[k].id));
  }
  // The survivors complete; `gone` (by index) were killed or declared dead.
  void expectSurvived(const std::vector<std::size_t>& gone, int gone_exit) {
    const auto code = monitor->waitFor(60s);
    ASSERT_TRUE(code.has_value()) << "the monitor did not end\n" << fleet.logs();
    EXPECT_EQ(*code, 0) << fleet.logs();
    for (std::size_t k = 0; k < agents.size(); ++k) {
      const auto agent_code = agents[k]->waitFor(20s);
      ASSERT_TRUE(agent_code.has_value()) << "robot index " << k << " did not end\n" << fleet.logs();
      const bool was_gone = std::find(gone.begin(), gone.end(), k) != gone.end();
      EXPECT_EQ(*agent_code, was_gone ? gone_exit : 0) << "robot index " << k << "\n" << fleet.logs();
    }
    const nlohmann::json report = fleet.report();
    EXPECT_EQ(report["complete"], true) << report.dump(1);
    EXPECT_EQ(report["covered_mini_cells"], report["coverable_mini_cells"]);
    EXPECT_FALSE(report["replans"].empty());
    // The monitor learns of a death from the commit: one ack round after the first detection.
    const double bound = (mission.timing.dead_after_ms + mission.timing.heartbeat_period_ms) / 1000.0 + 0.05;
    for (const std::size_t k : gone) {
      const auto& r = report["robots"][k];
      EXPECT_EQ(r["dead"], true) << "robot index " << k;
      EXPECT_LE(r["detection_s"].get<double>(), bound) << "robot index " << k;
      std::cout << "[ measured ] robot " << r["id"] << " declared dead " << r["detection_s"] << " s after its last heartbeat\n";
    }
    expectOneVerdict(report, gone);
    for (const auto& replan : report["replans"]) {
      EXPECT_FALSE(replan["replan_s"].is_null()) << replan.dump();
      std::cout << "[ measured ] epoch " << replan["epoch"] << " (" << replan["kind"].get<std::string>() << ", "
                << replan["participants"].size() << " participants): " << replan["replan_s"]
                << " s from commit to the last new route\n";
    }
  }
};

TEST(Drill, OneOfFourKilledDuringPlanning) {
  // At cell level (block 1) the yard takes a few seconds to plan; on blocks it would be done.
  Drill d("yard-4.yaml", dodge::config::ReplanParticipants::all, 400, 1);
  ASSERT_TRUE(waitForLine(*d.agents[2], "heard: planning", 20s)) << d.fleet.logs();
  std::this_thread::sleep_for(800ms);
  ASSERT_EQ(d.agents[2]->output().find("planned in"), std::string::npos) << "planning ended too soon for the drill";
  d.agents[2]->signal(SIGKILL);
  d.expectSurvived({2}, 128 + SIGKILL);
}

TEST(Drill, OneOfEightKilledWhileDrivingNeighboursReplan) {
  Drill d("terrain-8.yaml", dodge::config::ReplanParticipants::neighbours, 40);
  ASSERT_TRUE(waitAlongRoute(*d.agents[3], 0.4, 40)) << d.fleet.logs();
  d.agents[3]->signal(SIGKILL);
  d.expectSurvived({3}, 128 + SIGKILL);
  const nlohmann::json report = d.fleet.report();
  ASSERT_FALSE(report["replans"].empty());
  EXPECT_EQ(report["replans"][0]["kind"], "execution");
  EXPECT_LT(report["replans"][0]["participants"].size(), 7U) << "neighbours only, not every survivor";
}

// On 2 x 2 blocks: the first plan and the re-plan both go over the wire as block choices. The
// robot leaves with SIGTERM: a SIGKILL drill on blocks too would add a run of Fast DDS 2.9's
// lease-expiry assertion in a survivor that is exiting at the same moment (seen once here; the
// SIGKILL drills above keep that case).
TEST(Drill, ARobotLeavingWhileDrivingIsReplannedOnBlocksByAllSurvivors) {
  Drill d("terrain-8.yaml", dodge::config::ReplanParticipants::all, 40, 2);
  ASSERT_TRUE(waitAlongRoute(*d.agents[2], 0.4, 40)) << d.fleet.logs();
  d.agents[2]->signal(SIGTERM);
  d.expectSurvived({2}, 128 + SIGTERM);
  EXPECT_NE(d.fleet.logs().find("robots re-plan"), std::string::npos);
  EXPECT_NE(d.fleet.logs().find("on 2x2 blocks"), std::string::npos) << d.fleet.logs();
  const nlohmann::json report = d.fleet.report();
  ASSERT_FALSE(report["replans"].empty());
  EXPECT_EQ(report["replans"][0]["participants"].size(), 7U);
}

// The same with cell-level plans and a SIGKILL.
TEST(Drill, OneOfEightKilledWhileDrivingAllSurvivorsReplan) {
  Drill d("terrain-8.yaml", dodge::config::ReplanParticipants::all, 40);
  ASSERT_TRUE(waitAlongRoute(*d.agents[2], 0.4, 40)) << d.fleet.logs();
  d.agents[2]->signal(SIGKILL);
  d.expectSurvived({2}, 128 + SIGKILL);
  const nlohmann::json report = d.fleet.report();
  ASSERT_FALSE(report["replans"].empty());
  EXPECT_EQ(report["replans"][0]["participants"].size(), 7U);
}

TEST(Drill, TwoOfEightKilledAtDifferentTimes) {
  Drill d("terrain-8.yaml", dodge::config::ReplanParticipants::all, 30);
  ASSERT_TRUE(waitAlongRoute(*d.agents[1], 0.2, 30)) << d.fleet.logs();
  d.agents[1]->signal(SIGKILL);
  // The second dies while driving its re-planned route (a death during a re-plan's planning is
  // replan_test's: with the trained policy such a re-plan can take tens of seconds here).
  ASSERT_TRUE(waitForLine(*d.agents[6], "re-planned epoch 1", 30s)) << d.fleet.logs();
  std::this_thread::sleep_for(400ms);
  d.agents[6]->signal(SIGKILL);
  d.expectSurvived({1, 6}, 128 + SIGKILL);
}

TEST(Drill, AStoppedRobotIsDeclaredDeadAndStopsWhenResumed) {
  Drill d("terrain-8.yaml", dodge::config::ReplanParticipants::all, 30);
  ASSERT_TRUE(waitAlongRoute(*d.agents[4], 0.3, 30)) << d.fleet.logs();
  d.agents[4]->signal(SIGSTOP);
  ASSERT_TRUE(waitForLine(*d.agents[0], "epoch 1 committed", 15s)) << d.fleet.logs();
  std::this_thread::sleep_for(500ms);
  d.agents[4]->signal(SIGCONT);
  d.expectSurvived({4}, 4);  // dodge-agent's exit status when the fleet declared it dead
  EXPECT_EQ(d.fleet.report()["robots"][4]["came_back"], true);
}

// SIGTERM: the robot announces that it leaves, so the fleet need not wait for the timeout.
TEST(Drill, ARobotStoppedWithSigtermLeavesAndIsReplannedAtOnce) {
  Drill d("terrain-8.yaml", dodge::config::ReplanParticipants::neighbours, 30);
  ASSERT_TRUE(waitAlongRoute(*d.agents[0], 0.3, 30)) << d.fleet.logs();
  d.agents[0]->signal(SIGTERM);
  d.expectSurvived({0}, 128 + SIGTERM);
  EXPECT_LT(d.fleet.report()["robots"][0]["detection_s"].get<double>(),
            d.mission.timing.dead_after_ms / 1000.0 / 2) << "declared on its leaving beat, not on the timeout";
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// The browser view during a drill, in a real browser: dodge-monitor --http, headless Chromium on
// the page (tests/system/headless-chromium.sh: nothing but loopback), and
// tests/system/browser_watch.py reading what the page shows over the DevTools protocol. Screenshots (during.png once the page lists the death, complete.png at the end) go
// to the build tree's tests/system/browser/, kept after the test.
TEST(Browser, TheLiveViewShowsADrillItsDeathAndItsVerdict) {
  Fleet fleet(domainId());
  const double speed = 100;
  const dodge::config::Mission mission = drillMission("yard-4.yaml", dodge::config::ReplanParticipants::neighbours, speed, 0);
  const std::string file = fleet.write("yard-4.yaml", mission);
  const int http_port = 18000 + domainId();
  const int cdp_port = 19000 + domainId();
  const std::string url = "http://127.0.0.1:" + std::to_string(http_port) + "/";
  ChildProcess& monitor = fleet.monitor(file, 60, {"--http", "127.0.0.1:" + std::to_string(http_port)});
  ASSERT_TRUE(waitForLine(monitor, "live view at " + url, 10s)) << fleet.logs();
  fleet.other({"/bin/bash", DODGE_HEADLESS_CHROMIUM, std::to_string(cdp_port), (fleet.dir() / "chromium").string(), url},
              "chromium");
  const fs::path shots = fs::path(DODGE_BROWSER_OUTPUT_DIR);
  ChildProcess& watch = fleet.other({"/usr/bin/python3", DODGE_BROWSER_WATCH, std::to_string(cdp_port), shots.string(), "90"}, "watch");
  std::vector<ChildProcess*> agents;
  for (const auto& r : mission.robots) agents.push_back(&fleet.agent(file, r.id));
  ASSERT_TRUE(waitAlongRoute(*agents[1], 0.25, speed)) << fleet.logs();
  agents[1]->signal(SIGKILL);
  const auto code = monitor.waitFor(60s);
  ASSERT_TRUE(code.has_value()) << fleet.logs();
  EXPECT_EQ(*code, 0) << fleet.logs();
  const auto watched = watch.waitFor(30s);
  ASSERT_TRUE(watched.has_value()) << "the page never said complete\n" << fleet.logs();
  EXPECT_EQ(*watched, 0) << fleet.logs();
  const std::string out = watch.output();
  const auto last = out.rfind("{\"connection\"");
  ASSERT_NE(last, std::string::npos) << out;
  const nlohmann::json shown = nlohmann::json::parse(out.substr(last, out.find('\n', last) - last));
  const std::string dead = std::to_string(mission.robots[1].id);
  EXPECT_EQ(shown["robots"], "4") << shown.dump();
  EXPECT_EQ(shown["rows"], 4) << shown.dump();
  EXPECT_EQ(shown["coverage"], "100.0%") << shown.dump();
  EXPECT_EQ(shown["verdict"].get<std::string>().rfind("complete despite 1 death: robot " + dead + " at ", 0), 0U) << shown.dump();
  EXPECT_NE(shown["events"].get<std::string>().find("robot " + dead + " declared dead"), std::string::npos) << shown.dump();
  EXPECT_NE(shown["events"].get<std::string>().find("re-plan committed"), std::string::npos) << shown.dump();
  // What the page showed is what the report says.
  EXPECT_EQ(shown["verdict"], fleet.report()["verdict"]["words"]);
  EXPECT_TRUE(fs::is_regular_file(shots / "during.png"));
  EXPECT_TRUE(fs::is_regular_file(shots / "complete.png"));
  std::cout << "[ measured ] page delay median " << shown["latency_ms"].get<std::string>() << " ms over "
            << shown["updates"].get<std::string>() << " updates; screenshots in " << shots.string() << "\n";
}

}  // namespace
