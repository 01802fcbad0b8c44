// The fleet on a simulated robot network (deploy/netfleet.sh): every daemon and the monitor in
// a network namespace of its own, the LAN profile, and the network faults of README "The fleet
// on a network": packet loss, a cut link, a split fleet, a death during the split. Each test runs
// the script as a user would and reads what it left: the monitor's report.json, the daemons'
// logs and exit statuses (netfleet.log). Needs root (CI and sessions have it); the script removes
// every namespace it made. What a test measured is printed as "[ measured ]".

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "dds_domain.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using dodge::testing_support::ChildProcess;
using dodge::testing_support::TempDir;
using namespace std::chrono_literals;

std::string readFile(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct FleetRun {
  TempDir dir;
  fs::path out = dir.path() / "out";
  int status = -1;
  nlohmann::json report;
  std::map<int, int> exits;  // robot id -> exit status

  std::string agentLog(int id) const { return readFile(out / ("agent-" + std::to_string(id) + ".log")); }
  std::string logs() const {
    std::string all = "---- netfleet.log\n" + readFile(out / "netfleet.log") + "---- monitor.log\n" + readFile(out / "monitor.log");
    for (const auto& [id, code] : exits) all += "---- agent-" + std::to_string(id) + ".log\n" + agentLog(id);
    return all;
  }
  // The fleet's plan time: the shortest "planned in X s" (epoch 0), that of the robot that began
  // last, once it had heard every robot (the others began earlier and waited for it).
  double planSeconds() const { return plannedIn().front(); }
  // The longest: discovery of the last robot included.
  double planAndJoinSeconds() const { return plannedIn().back(); }
  std::vector<double> plannedIn() const {
    std::vector<double> all;
    const std::regex planned("planned in ([0-9.]+) s");
    for (const auto& [id, code] : exits) {
      std::smatch m;
      const std::string log = agentLog(id);
      if (std::regex_search(log, m, planned)) all.push_back(std::stod(m[1]));
    }
    std::sort(all.begin(), all.end());
    if (all.empty()) all.push_back(0.0);
    return all;
  }
  std::set<std::string> digests() const {
    std::set<std::string> all;
    const std::regex digest("planned in [0-9.]+ s: .*replica digest ([0-9a-f]+)");
    for (const auto& [id, code] : exits) {
      std::smatch m;
      const std::string log = agentLog(id);
      if (std::regex_search(log, m, digest)) all.insert(m[1]);
    }
    return all;
  }
  int falseDeaths() const {
    int n = 0;
    for (const auto& [id, code] : exits) {
      const std::string log = agentLog(id);
      for (auto at = log.find("(silent)"); at != std::string::npos; at = log.find("(silent)", at + 1)) ++n;
    }
    return n;
  }
};

// Runs deploy/netfleet.sh 8 with `faults` on configs/missions/terrain-8.yaml.
void runFleet(FleetRun& run, const std::vector<std::string>& faults, const std::string& script = DODGE_NETFLEET_SCRIPT) {
  ASSERT_EQ(geteuid(), 0U) << "network namespaces need root: run the tests as root (CI does)";
  std::vector<std::string> argv{"/bin/bash", script, "8", "--out", run.out.string(), "--timeout", "150"};
  argv.insert(argv.end(), faults.begin(), faults.end());
  ChildProcess fleet(argv, run.dir.path() / "netfleet.out", {"DODGE_BUILD_DIR=" DODGE_BUILD_DIR});
  const auto code = fleet.waitFor(200s);
  ASSERT_TRUE(code.has_value()) << "netfleet.sh did not end\n" << fleet.output();
  run.status = *code;
  const std::string log = readFile(run.out / "netfleet.log");
  const std::regex exited("robot ([0-9]+) exited ([0-9]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), exited); it != std::sregex_iterator(); ++it) {
    run.exits[std::stoi((*it)[1])] = std::stoi((*it)[2]);
  }
  ASSERT_EQ(run.exits.size(), 8U) << fleet.output() << run.logs();
  std::ifstream in(run.out / "report.json");
  ASSERT_TRUE(in) << "no report.json\n" << fleet.output() << run.logs();
  run.report = nlohmann::json::parse(in);
  // Nothing of the run is left: no namespace of any netfleet run (they run one at a time).
  std::string namespaces;
  if (FILE* list = popen("ip netns list", "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof buffer, list) != nullptr) namespaces += buffer;
    pclose(list);
  }
  EXPECT_EQ(namespaces.find("dnf"), std::string::npos) << namespaces;
}

void expectComplete(const FleetRun& run) {
  EXPECT_EQ(run.status, 0) << run.logs();
  EXPECT_EQ(run.report["complete"], true) << run.logs();
  EXPECT_EQ(run.report["covered_mini_cells"], run.report["coverable_mini_cells"]);
}

// After a cut or a split: the robots that the winning branch of commits holds dead (one of
// `sides`: which side wins depends on the dead sets, replan.hpp "Partitions") stop once they hear
// it (exit 4), the `killed` ones were killed, every other robot finishes (0), the fleet covered
// every cell, and the double coverage is at most the routes' transit over covered ground plus
// what the stopped robots drove after the fleet last heard their progress (FleetView::
// multiplyDrivenMiniCells): a cell two robots drive is either on a route that found it covered,
// or one of them was a robot cut off from the fleet.
void expectHealed(const FleetRun& run, const std::vector<std::set<int>>& sides, const std::set<int>& killed = {}) {
  expectComplete(run);
  std::set<int> stopped;
  int driven_while_dead = 0;
  int left_to_drive = 0;
  for (const auto& replan : run.report["replans"]) {
    if (replan["superseded"]) continue;
    const auto& dead = replan["dead"];
    for (std::size_t k = 0; k < dead.size(); ++k) {
      const int id = dead[k];
      if (killed.count(id) != 0 || !stopped.insert(id).second) continue;
      const int heard = replan["dead_progress"][k].get<int>();
      for (const auto& r : run.report["robots"]) {
        if (r["id"] != id) continue;
        driven_while_dead += std::max(0, r["driven_mini_cells"].get<int>() - heard);
      }
      std::ifstream route(run.out / ("route-" + std::to_string(id) + ".csv"));
      int lines = -1;  // the header
      for (std::string line; std::getline(route, line);) ++lines;
      left_to_drive += std::max(0, lines - heard);
    }
  }
  bool one_side = false;
  for (const auto& side : sides) {
    std::set<int> expected;
    for (const int id : side) {
      if (killed.count(id) == 0) expected.insert(id);
    }
    one_side = one_side || stopped == expected;
  }
  EXPECT_TRUE(one_side) << "the robots held dead are not one side of the cut\n" << run.report["replans"].dump();
  for (const auto& [id, code] : run.exits) {
    const int expected = killed.count(id) != 0 ? 128 + 9 : stopped.count(id) != 0 ? 4 : 0;
    EXPECT_EQ(code, expected) << "robot " << id << "\n" << run.agentLog(id);
  }
  const int twice = run.report["double_covered_mini_cells"];
  const int transit = run.report["transit_mini_cells"];
  EXPECT_GT(twice, 0) << "a cut robot drives on: some cells are driven twice";
  EXPECT_LE(twice, transit + driven_while_dead) << run.report.dump();
  std::string ids;
  for (const int id : stopped) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  std::cout << "[ measured ] complete; robots " << ids << " stopped after the heal; driven twice " << twice
            << " mini-cells (" << run.report["double_covered_m2"] << " m2): transit over covered ground " << transit
            << ", the stopped robots drove " << driven_while_dead << " after the fleet last heard them and had "
            << left_to_drive << " left then\n";
}

TEST(NetFleet, EightRobotsInNamespacesOfTheirOwnPlanWhatTheyPlanOverLoopbackWithOrWithoutSecurity) {
  FleetRun lan;
  runFleet(lan, {});
  expectComplete(lan);
  for (const auto& [id, code] : lan.exits) EXPECT_EQ(code, 0) << "robot " << id;
  // The same mission over loopback, one network stack.
  FleetRun loopback;
  ChildProcess local({"/bin/bash", DODGE_LAUNCH_LOCAL_SCRIPT, "8", "--mission", DODGE_CONFIGS_DIR "/missions/terrain-8.yaml",
                      "--out", loopback.out.string(), "--domain",
                      // a fleet_test domain, locked as fleet_test locks it
                      std::to_string(dodge::testing_support::lockDdsDomain(1, 99))},
                     loopback.dir.path() / "launch.out", {"DODGE_BUILD_DIR=" DODGE_BUILD_DIR});
  ASSERT_EQ(local.waitFor(150s), 0) << local.output();
  for (int id = 0; id < 8; ++id) loopback.exits[id] = 0;
  ASSERT_EQ(lan.digests().size(), 1U) << lan.logs();
  EXPECT_EQ(lan.digests(), loopback.digests()) << "the same replica digest as over loopback";
  EXPECT_LE(lan.planSeconds(), 1.5 * loopback.planSeconds() + 0.5) << lan.logs();
  std::cout << "[ measured ] plan time " << lan.planSeconds() << " s in namespaces (LAN profile), "
            << loopback.planSeconds() << " s over loopback\n";
  // DDS Security on (netfleet.sh --secure: PKI-DH, Access-Permissions, AES-GCM-GMAC): the same plan.
  FleetRun secured;
  runFleet(secured, {"--secure"});
  expectComplete(secured);
  for (const auto& [id, code] : secured.exits) EXPECT_EQ(code, 0) << "robot " << id;
  EXPECT_NE(secured.agentLog(0).find("DDS Security on as robot-0"), std::string::npos) << secured.agentLog(0);
  EXPECT_EQ(secured.digests(), lan.digests()) << secured.logs();
  std::cout << "[ measured ] plan time " << secured.planSeconds() << " s in namespaces with DDS Security ("
            << secured.planAndJoinSeconds() << " s with the last robot's discovery), " << lan.planSeconds() << " s ("
            << lan.planAndJoinSeconds() << " s) without\n";
}

TEST(NetFleet, TenPercentLossCompletesWithoutAFalseDeathWithinTwiceThePlanTimeWithoutLoss) {
  FleetRun clean;
  runFleet(clean, {});
  expectComplete(clean);
  FleetRun run;
  runFleet(run, {"--loss", "10"});
  expectComplete(run);
  EXPECT_EQ(run.falseDeaths(), 0) << run.logs();
  for (const auto& [id, code] : run.exits) EXPECT_EQ(code, 0) << "robot " << id;
  EXPECT_EQ(run.digests(), clean.digests()) << run.logs();
  // The bound, with half a second for a loaded machine (as the LAN test above has).
  EXPECT_LE(run.planSeconds(), 2.0 * clean.planSeconds() + 0.5) << run.logs();
  std::cout << "[ measured ] 10% loss: plan time " << run.planSeconds() << " s (" << run.planAndJoinSeconds()
            << " s with the last robot's discovery) against " << clean.planSeconds() << " s without loss, false deaths "
            << run.falseDeaths() << "\n";
}

TEST(NetFleet, ThirtyPercentLossCompletesAndEveryRobotDeclaredDeadIsReplanned) {
  FleetRun run;
  runFleet(run, {"--loss", "30"});
  expectComplete(run);
  std::set<int> replanned;
  for (const auto& replan : run.report["replans"]) {
    if (!replan["superseded"]) {
      for (const auto& id : replan["dead"]) replanned.insert(id.get<int>());
    }
  }
  for (const auto& [id, code] : run.exits) {
    EXPECT_TRUE(code == 0 || (code == 4 && replanned.count(id) != 0)) << "robot " << id << " exited " << code;
  }
  std::cout << "[ measured ] 30% loss: plan time " << run.planSeconds() << " s (" << run.planAndJoinSeconds()
            << " s with the last robot's discovery), robots declared dead " << replanned.size()
            << "\n";
}

TEST(NetFleet, ARobotCutOffLongerThanTheTimeoutIsReplannedAndStopsWhenItHearsTheFleet) {
  FleetRun run;
  runFleet(run, {"--cut", "3:4:3"});
  expectHealed(run, {{3}});
}

TEST(NetFleet, AFleetSplitInTwoKeepsOneHalfAfterTheHealAndCoversEverything) {
  FleetRun run;
  runFleet(run, {"--split", "4:3"});
  expectHealed(run, {{0, 1, 2, 3}, {4, 5, 6, 7}});
}

TEST(NetFleet, ARobotKilledWhileTheFleetIsSplitLosesNoCell) {
  FleetRun run;
  runFleet(run, {"--split", "4:4", "--kill", "2:5"});
  expectHealed(run, {{0, 1, 2, 3}, {4, 5, 6, 7}}, {2});
}

}  // namespace
