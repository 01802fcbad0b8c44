#pragma once
// Whole fleets for system tests: dodge-monitor and dodge-agent processes on one DDS domain,
// each a ChildProcess killed and reaped when the Fleet goes, whatever happened. The including
// test defines DODGE_CONFIGS_DIR, DODGE_AGENT_BIN and DODGE_MONITOR_BIN.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/policy/dodge_planner.hpp"
#include "temp_dir.hpp"

namespace dodge::testing_support {

// A mission of configs/missions made fast for tests: driving at `speed` mini-cells a second,
// heartbeats every 50 ms, start-up waiting at most `start_timeout_s`.
inline dodge::config::Mission testMission(const std::string& name, int start_timeout_s = 20, double speed = 400) {
  dodge::config::Mission m = dodge::config::loadMission(std::filesystem::path(DODGE_CONFIGS_DIR) / "missions" / name);
  m.execution.speed_cells_per_s = speed;
  m.timing.heartbeat_period_ms = 50;
  m.timing.start_timeout_s = start_timeout_s;
  return m;
}

class Fleet {
 public:
  explicit Fleet(int domain) : domain_(domain), out_(dir_.path() / "out") {}
  // Reaps every process (killing those still running), then removes the shared-memory port files
  // of this test's domain (fastrtps_port<N>, its _el lock and sem.*_mutex, N in the domain's
  // port range 7400 + 250 * domain ..+249) that a killed process leaves behind. The domain is
  // this process's alone (dds_domain.hpp) and its participants are all gone now.
  ~Fleet() {
    processes_.clear();
    const int first = 7400 + 250 * domain_;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
      const std::string name = entry.path().filename().string();
      for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
        if (!name.starts_with(prefix)) continue;
        const int port = std::atoi(name.c_str() + prefix.size());
        if (port >= first && port < first + 250) std::filesystem::remove(entry.path(), ec);
      }
    }
  }
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  std::string write(const std::string& name, const dodge::config::Mission& mission) const {
    return dir_.write(name, dodge::config::formatMission(mission)).string();
  }
  ChildProcess& agent(const std::string& mission, int id, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{DODGE_AGENT_BIN, "--mission", mission, "--id", std::to_string(id), "--domain",
                                  std::to_string(domain_), "--out", out_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return start(std::move(argv), "agent-" + std::to_string(id) + "-" + std::to_string(processes_.size()));
  }
  ChildProcess& monitor(const std::string& mission, int timeout_s, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{DODGE_MONITOR_BIN, "--mission", mission, "--domain", std::to_string(domain_), "--out",
                                  out_.string(), "--timeout", std::to_string(timeout_s), "--view", "plain"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return start(std::move(argv), "monitor");
  }
  // Any other process of the test (a browser, a watcher), reaped with the fleet.
  ChildProcess& other(std::vector<std::string> argv, const std::string& log_name) { return start(std::move(argv), log_name); }
  int domain() const { return domain_; }
  const std::filesystem::path& dir() const { return dir_.path(); }
  const std::filesystem::path& out() const { return out_; }
  nlohmann::json report() const {
    std::ifstream in(out_ / "report.json");
    return nlohmann::json::parse(in);
  }
  // Every process's output, for failure messages.
  std::string logs() const {
    std::ostringstream all;
    for (const auto& p : processes_) all << "---- " << p->program() << " (pid " << p->pid() << ")\n" << p->output();
    return all.str();
  }

 private:
  ChildProcess& start(std::vector<std::string> argv, const std::string& log_name) {
    processes_.push_back(std::make_unique<ChildProcess>(std::move(argv), dir_.path() / (log_name + ".log"), env_));
    return *processes_.back();
  }

  int domain_;
  TempDir dir_;
  std::filesystem::path out_;
  std::vector<std::string> env_;
  std::vector<std::unique_ptr<ChildProcess>> processes_;  // killed and reaped when the fleet goes
};

// The route file a robot wrote: its waypoints, one line each after the header.
inline int routeLines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  int n = -1;  // the header
  while (std::getline(in, line)) ++n;
  return n;
}

// The monitor exits 0 (complete coverage, every robot finished) and its report agrees: every
// robot planned on the same replica, every free mini-cell was driven, nothing was dropped.
inline void expectCompleteMission(Fleet& fleet, ChildProcess& monitor, std::vector<ChildProcess*> agents,
                           std::size_t robots, std::chrono::milliseconds within) {
  const auto code = monitor.waitFor(within);
  ASSERT_TRUE(code.has_value()) << "the monitor did not end within " << within.count() << " ms\n" << fleet.logs();
  EXPECT_EQ(*code, 0) << fleet.logs();
  for (ChildProcess* a : agents) {
    const auto agent_code = a->waitFor(std::chrono::seconds(10));
    ASSERT_TRUE(agent_code.has_value()) << "an agent did not end after the mission\n" << fleet.logs();
    EXPECT_EQ(*agent_code, 0) << fleet.logs();
    EXPECT_NE(a->output().find("peers' digests differing 0"), std::string::npos) << a->output();
  }
  const nlohmann::json report = fleet.report();
  EXPECT_EQ(report["complete"], true);
  EXPECT_EQ(report["coverage_fraction"], 1.0);
  EXPECT_EQ(report["covered_mini_cells"], report["coverable_mini_cells"]);
  EXPECT_EQ(report["replicas_agree"], true) << report.dump(1);
  ASSERT_EQ(report["robots"].size(), robots);
  for (const auto& r : report["robots"]) {
    EXPECT_EQ(r["mini_cells_covered"], r["route_length"]) << "robot " << r["id"];
    EXPECT_EQ(routeLines(fleet.out() / ("route-" + r["id"].dump() + ".csv")), r["route_length"].get<int>())
        << "robot " << r["id"];
  }
  EXPECT_GE(report["ratio"].get<double>(), 1.0);
}

// What the learned planner makes of `mission` in one process, with the mission's options.
inline dodge::plan::Partition singleProcessPlan(const dodge::config::Mission& mission) {
  dodge::policy::DodgeOptions options;
  options.policy = mission.policy;
  options.block = mission.planning.block;
  options.gamma = mission.planning.gamma;
  options.post_pass = mission.planning.post_pass;
  std::vector<dodge::map::CellId> starts;
  for (const auto& r : mission.robots) starts.push_back(mission.grid.id(r.cell));
  return dodge::policy::DodgePlanner(options).plan({&mission.grid, starts, mission.planning.seed});
}

}  // namespace dodge::testing_support
