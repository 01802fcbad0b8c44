// The daemons' command lines: what a user types wrong is named, and nothing starts.
#include "dodge/agent/daemon.hpp"
#include "dodge/agent/dds_node.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "dodge/core/error.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/policy/policy_file.hpp"
#include "temp_dir.hpp"
#include "dodge/monitor/monitor_app.hpp"

namespace dodge::agent {
namespace {

std::string usageError(const std::vector<std::string>& args) {
  try {
    parseAgentArgs(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(AgentArgs, ParsesEveryOption) {
  const auto o = parseAgentArgs(
      {"--mission", "m.yaml", "--id", "3", "--domain", "42", "--out", "o", "--dds-profile", "p.xml", "--threads", "2"});
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->mission, "m.yaml");
  EXPECT_EQ(o->id, 3);
  EXPECT_EQ(o->domain, 42);
  EXPECT_EQ(o->out_dir, "o");
  EXPECT_EQ(o->dds_profile, std::filesystem::path("p.xml"));
  EXPECT_EQ(o->threads, 2);
  EXPECT_EQ(parseAgentArgs({"--mission", "m.yaml", "--id", "3"})->threads, 1);
  EXPECT_FALSE(parseAgentArgs({"--help"}).has_value());
}

TEST(AgentArgs, MistakesAreNamed) {
  EXPECT_EQ(usageError({"--id", "1"}), "dodge-agent: --mission: expected a mission file, found nothing\nhint: dodge-agent --help");
  EXPECT_EQ(usageError({"--mission", "m.yaml"}), "dodge-agent: --id: expected this robot's id, found nothing");
  EXPECT_EQ(usageError({"--mission", "m.yaml", "--id", "-1"}),
            "dodge-agent: --id: expected an integer in [0, 2147483647], found '-1'");
  // Past the shipped policy's 20 robots: what the mission's policy allows is checked later.
  EXPECT_EQ(parseAgentArgs({"--mission", "m.yaml", "--id", "25"})->id, 25);
  EXPECT_EQ(usageError({"--mission", "m.yaml", "--id", "1", "--domain", "233"}),
            "dodge-agent: --domain: expected an integer in [0, 232], found '233'");
  EXPECT_EQ(usageError({"--mission", "m.yaml", "--id", "1", "--threads", "0"}),
            "dodge-agent: --threads: expected an integer in [1, 256], found '0'");
  EXPECT_EQ(usageError({"--mission", "m.yaml", "--id", "1", "--speed", "3"}),
            "dodge-agent: unknown option '--speed'\nhint: dodge-agent --help lists the options");
}

// The ids a robot may have are the policy's occupancy slots (C_l), not a number fixed here.
TEST(Agent, AnIdBeyondThePolicysCapacityIsNamedBeforeAnythingStarts) {
  const testing_support::TempDir dir;
  policy::PolicyConfig c;
  c.d = 16;
  c.d_ff = 16;
  c.max_robots = 4;
  Rng rng(1);
  policy::PolicyParams<float> p;
  p.initialize(c, rng);
  policy::savePolicy(dir.file("small.policy"), c, p);
  const map::Terrain t = map::generateTerrain({8, 8, 3, 2});
  std::string yaml = "map:\n  terrain: {rows: 8, cols: 8, seed: 3}\npolicy: small.policy\nrobots:\n";
  for (int k = 0; k < 2; ++k) {
    const map::Cell cell = t.grid.cell(t.starts[static_cast<std::size_t>(k)]);
    yaml += "  - {id: " + std::to_string(k * 5) + ", start: {cell: [" + std::to_string(cell.row) + ", " +
            std::to_string(cell.col) + "]}}\n";
  }
  std::ofstream(dir.file("m.yaml")) << yaml;
  AgentOptions o;
  o.mission = dir.file("m.yaml");
  o.id = 5;
  const std::atomic<int> stop{0};
  std::ostringstream log;
  try {
    runAgent(o, stop, log);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("small.policy: the policy handles robot ids 0..3 (C_l), found --id 5"), std::string::npos)
        << e.what();
  }
}

TEST(MonitorArgs, ParsesAndNamesMistakes) {
  const auto o = monitor::parseMonitorArgs({"--mission", "m.yaml", "--timeout", "30", "--view", "plain"});
  ASSERT_TRUE(o.has_value());
  EXPECT_EQ(o->timeout_s, 30);
  EXPECT_EQ(o->view, monitor::ViewMode::plain);
  try {
    monitor::parseMonitorArgs({"--mission", "m.yaml", "--view", "fancy"});
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "dodge-monitor: --view: expected tty, plain, none or auto, found 'fancy'");
  }
}

// Without a profile chosen by the user, the default must exist: a missing one is named.
TEST(DdsProfile, AMissingDefaultProfileIsNamed) {
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  try {
    selectDdsProfile(std::nullopt, "/nonexistent/loopback.xml");
    FAIL() << "no error";
  } catch (const DdsError& e) {
    EXPECT_STREQ(e.what(),
                 "the default profile: expected a Fast DDS XML profile file, found no file at /nonexistent/loopback.xml");
  }
  const auto choice = selectDdsProfile(std::nullopt, std::filesystem::path(DODGE_CONFIGS_DIR) / "dds" / "loopback.xml");
  EXPECT_FALSE(choice.chosen_by_user);
  EXPECT_EQ(std::string(std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE")), choice.file.string());
}

// A profile nobody chose that is not loopback-only is refused before any participant exists, so
// a wrong default never sends discovery multicast out of the machine. (lan.xml is such a
// profile; it is only parsed here.)
TEST(DdsProfile, ADefaultThatIsNotLoopbackOnlyIsRefused) {
  const auto lan = std::filesystem::path(DODGE_CONFIGS_DIR) / "dds" / "lan.xml";
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", lan.c_str(), 1);
  try {
    DdsNode node(7, "daemon_test", DdsRole::robot, DdsProfileChoice{lan, false});
    FAIL() << "a participant was created";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a loopback-only participant profile (is_default_profile), found a UDPv4 "
                                         "transport without an interface whitelist"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dodge::agent
