// The kill drill on the default profile (configs/dds/loopback.xml): three long-lived DDS
// participants (dds-churn-node, each with a daemon's traffic) while a fourth is started, heard,
// killed with SIGKILL at a random moment of its traffic and started again, 50 times. Every peer
// must live through all of it, and every restart must be discovered both ways (each peer hears
// the new incarnation, the new one hears every peer) within kDiscovery. What it measured is
// printed as "[ measured ]".
//
// DODGE_CHURN_PROFILE=FILE runs it on another profile (README "DDS profiles" compares one
// with shared memory); DODGE_CHURN_KILLS=N changes the count.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds_domain.hpp"
#include "temp_dir.hpp"

namespace {

using dodge::testing_support::ChildProcess;
using dodge::testing_support::TempDir;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kDiscovery = 10s;

// Domains 232 (the others are taken by fleet_test, dds_smoke_test and ros_path_test).
int domainId() {
  static const int id = dodge::testing_support::lockDdsDomain(232, 1);
  return id;
}

int envInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value == nullptr ? fallback : std::atoi(value);
}

// The incarnation in a node's "up ID INCARNATION" line, or "" before it is up.
std::string upIncarnation(const std::string& output) {
  std::istringstream in(output);
  std::string word, id, incarnation;
  while (in >> word) {
    if (word == "up" && in >> id >> incarnation) return incarnation;
  }
  return {};
}

bool heard(const std::string& output, int id, const std::string& incarnation) {
  return output.find("heard " + std::to_string(id) + " " + incarnation + "\n") != std::string::npos;
}

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TEST(Churn, FiftyKillsInARowAbortNoPeerAndEveryRestartIsDiscovered) {
  TempDir dir;
  std::vector<std::string> env;
  if (const char* profile = std::getenv("DODGE_CHURN_PROFILE")) env.push_back(std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + profile);
  const int kills = envInt("DODGE_CHURN_KILLS", 50);
  const auto node = [&](int id, const std::string& log) {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{DODGE_CHURN_NODE_BIN, "--domain", std::to_string(domainId()), "--id", std::to_string(id),
                                 "--seconds", "300"},
        dir.path() / log, env);
  };
  constexpr int kPeers = 3;
  constexpr int kVictim = kPeers;
  std::vector<std::unique_ptr<ChildProcess>> peers;
  for (int id = 0; id < kPeers; ++id) peers.push_back(node(id, "peer-" + std::to_string(id) + ".log"));
  const auto peerLogs = [&] {
    std::string all;
    for (int id = 0; id < kPeers; ++id) all += "---- peer " + std::to_string(id) + "\n" + peers[id]->output();
    return all;
  };

  std::mt19937 random(20261217);
  std::vector<double> discovery;
  for (int kill = 0; kill < kills; ++kill) {
    auto victim = node(kVictim, "victim-" + std::to_string(kill) + ".log");
    const auto started = Clock::now();
    std::string incarnation;
    bool discovered = false;
    while (!discovered && Clock::now() - started < kDiscovery) {
      std::this_thread::sleep_for(5ms);
      if (incarnation.empty()) incarnation = upIncarnation(victim->output());
      if (incarnation.empty()) continue;
      const std::string own = victim->output();
      discovered = true;
      for (int id = 0; id < kPeers; ++id) {
        discovered = discovered && heard(peers[id]->output(), kVictim, incarnation) && own.find("heard " + std::to_string(id) + " ") != std::string::npos;
      }
    }
    ASSERT_TRUE(discovered) << "restart " << kill << ": not discovered both ways within " << kDiscovery.count()
                            << " s (incarnation '" << incarnation << "')\n---- victim\n"
                            << victim->output() << peerLogs();
    discovery.push_back(secondsSince(started));
    // Killed somewhere in its traffic: 0-300 ms after everyone heard it.
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 300)(random)));
    victim->signal(SIGKILL);
    ASSERT_EQ(victim->waitFor(5s), 128 + SIGKILL);
    for (int id = 0; id < kPeers; ++id) {
      ASSERT_FALSE(peers[id]->poll().has_value()) << "peer " << id << " ended after kill " << kill << " with status "
                                                  << *peers[id]->poll() << "\n"
                                                  << peerLogs();
    }
  }
  for (auto& peer : peers) peer->signal(SIGTERM);
  for (int id = 0; id < kPeers; ++id) {
    const auto code = peers[id]->waitFor(10s);
    ASSERT_TRUE(code.has_value()) << "peer " << id << " did not stop on SIGTERM";
    EXPECT_EQ(*code, 0) << "peer " << id << "\n" << peerLogs();
  }
  std::sort(discovery.begin(), discovery.end());
  std::cout << "[ measured ] " << kills << " kills, every peer alive; restart discovered both ways in median "
            << discovery[discovery.size() / 2] << " s, worst " << discovery.back() << " s (from process start)\n";
}

}  // namespace
