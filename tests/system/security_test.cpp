// DDS Security drills (label drill): a fleet secured by `dodge security init` files, and the
// intruders it must refuse. Each test on its own DDS domain; every process is reaped when the
// test ends.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "dds_domain.hpp"
#include "dodge/agent/fleet_security.hpp"
#include "fleet.hpp"

namespace {

namespace fs = std::filesystem;
using dodge::testing_support::ChildProcess;
using dodge::testing_support::Fleet;
using dodge::testing_support::testMission;
using namespace std::chrono_literals;

// Domains 200..219, a share of ros_path_test's (the lock keeps tests apart; fleet_test takes
// 1..99, dds_smoke_test 100..199).
int domainId() {
  static const int id = dodge::testing_support::lockDdsDomain(200, 20);
  return id;
}

void initSecurity(const fs::path& dir, int robots) {
  dodge::agent::SecurityInitOptions options;
  for (int id = 0; id < robots; ++id) options.robot_ids.push_back(static_cast<std::uint32_t>(id));
  options.out = dir;
  dodge::agent::initFleetSecurity(options);
}

// The numbers of the last "security refused P participants ... and M ..." line of `log`.
std::pair<long, long> lastRefusals(const std::string& log) {
  static const std::regex line("security refused ([0-9]+) participants \\(authentication failed\\) and ([0-9]+)");
  std::pair<long, long> last{-1, -1};
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it) {
    last = {std::stol((*it)[1]), std::stol((*it)[2])};
  }
  return last;
}

// Three intruders publish heartbeats (a restart, if believed) and choices for robots of a
// secured 4-robot yard mission while it plans and drives: one with no certificate, one with a
// certificate of another CA, and fleet member robot 3 (a second participant with its files)
// speaking for robots 0, 1 and 2. The fleet never applies one: the plan is the single-process
// plan, every replica agrees, no robot restarts or dies; every robot and the monitor count the
// forged samples they dropped, and the monitor's report says how many.
TEST(SecurityDrill, IntrudersAreRefusedAndTheSecuredFleetCompletesWithTheOpenPlan) {
  Fleet fleet(domainId());
  const fs::path security = fleet.dir() / "security";
  const fs::path other_ca = fleet.dir() / "other-ca";
  initSecurity(security, 4);
  initSecurity(other_ca, 4);
  dodge::config::Mission yard = testMission("yard-4.yaml", 30, 100);
  yard.security_dir = security;
  const std::string mission = fleet.write("yard-4-secure.yaml", yard);

  const std::string domain = std::to_string(fleet.domain());
  const std::vector<std::string> intruder{DODGE_INTRUDER_BIN, "--domain", domain, "--mission", mission, "--seconds", "40"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv = intruder;
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  ChildProcess& no_cert = fleet.other(with({"--as", "0,1,2,3"}), "intruder-no-cert");
  ChildProcess& foreign = fleet.other(with({"--as", "1", "--security-dir", other_ca.string(), "--identity", "robot-1"}),
                                      "intruder-other-ca");
  ChildProcess& forger = fleet.other(with({"--as", "0,1,2", "--security-dir", security.string(), "--identity", "robot-3"}),
                                     "intruder-forger");
  std::this_thread::sleep_for(1s);  // the intruders are there before the fleet

  ChildProcess& monitor = fleet.monitor(mission, 60);
  std::vector<ChildProcess*> agents;
  for (int id = 0; id < 4; ++id) agents.push_back(&fleet.agent(mission, id));
  dodge::testing_support::expectCompleteMission(fleet, monitor, agents, 4, 65s);
  for (ChildProcess* i : {&no_cert, &foreign, &forger}) {
    i->signal(SIGTERM);
    ASSERT_TRUE(i->waitFor(10s).has_value()) << fleet.logs();
    EXPECT_NE(i->output().find("intruder: wrote "), std::string::npos) << i->output();
  }
  // Outsiders hear nothing of the fleet; the member does.
  EXPECT_NE(no_cert.output().find("; heard 0 samples"), std::string::npos) << no_cert.output();
  EXPECT_NE(foreign.output().find("; heard 0 samples"), std::string::npos) << foreign.output();
  EXPECT_EQ(forger.output().find("; heard 0 samples"), std::string::npos) << forger.output();

  const nlohmann::json report = fleet.report();
  EXPECT_EQ(report["rejected_total"], 0) << report.dump(1);
  EXPECT_EQ(report["security"]["on"], true);
  EXPECT_GT(report["security"]["refused_messages"].get<long>(), 0) << report.dump(1);
  const dodge::plan::Partition single = dodge::testing_support::singleProcessPlan(yard);
  for (std::size_t k = 0; k < yard.robots.size(); ++k) {
    EXPECT_EQ(report["robots"][k]["route_length"].get<std::size_t>(), 4 * single.subareas[k].cells.size()) << "robot " << k;
    EXPECT_EQ(report["robots"][k]["restarts"], 0) << "robot " << k;
  }
  EXPECT_TRUE(report["verdict"]["deaths"].empty()) << report.dump(1);
  // The participant without a certificate fails authentication with every robot and the monitor;
  // the other CA's with at least one of them (a failed handshake is reported by the side that
  // verifies the other's certificate first; the other side sees a handshake that never completes).
  long refused_participants = report["security"]["refused_participants"].get<long>();
  EXPECT_GE(refused_participants, 1) << report.dump(1);
  for (ChildProcess* a : agents) {
    const auto [participants, messages] = lastRefusals(a->output());
    EXPECT_GT(messages, 0) << a->output();
    EXPECT_GE(participants, 1) << a->output();
    refused_participants += participants;
    std::cout << "[ measured ] " << a->program() << ": refused " << participants << " participants, " << messages << " messages\n";
  }
  EXPECT_GE(refused_participants, 6);
  std::cout << "[ measured ] monitor: " << report["security"].dump() << "\n";
  for (ChildProcess* i : {&no_cert, &foreign, &forger}) std::cout << "[ measured ] " << i->output();
}

// A daemon whose files are missing refuses to start, naming the file.
TEST(SecurityDrill, ADaemonWithoutItsKeyRefusesToStartNamingTheFile) {
  Fleet fleet(domainId());
  const fs::path security = fleet.dir() / "security";
  initSecurity(security, 4);
  fs::remove(security / "robot-2" / "key.pem");
  dodge::config::Mission yard = testMission("yard-4.yaml");
  yard.security_dir = security;
  const std::string mission = fleet.write("yard-4-secure.yaml", yard);
  ChildProcess& agent = fleet.agent(mission, 2);
  const auto code = agent.waitFor(20s);
  ASSERT_TRUE(code.has_value()) << fleet.logs();
  EXPECT_NE(*code, 0);
  EXPECT_NE(agent.output().find((security / "robot-2" / "key.pem").string() + ": expected a PEM private key, found no file"),
            std::string::npos)
      << agent.output();
  EXPECT_EQ(agent.output().find("BEGIN"), std::string::npos) << "no key material in logs";
}

}  // namespace
