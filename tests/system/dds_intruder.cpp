// An intruder for the security drill (security_test.cpp): a DDS participant that speaks for
// robots of a secured fleet's mission. It writes a heartbeat (a new incarnation: a restart, if
// believed) and a plausible choice for each robot of --as every 20 ms, with the mission's hash,
// until --seconds have passed or SIGTERM; then prints what it wrote and heard:
//   intruder: wrote H heartbeats and C choices as robots 1,2; heard N samples
// With no --security-dir it joins without DDS Security; with --security-dir DIR --identity NAME
// it joins with those files (another CA's, or a fleet member's that forges the ids of others).
//
//   dds-intruder --domain D --mission FILE --as ID[,ID...] [--security-dir DIR --identity NAME] [--seconds S]

#include <csignal>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dodge/agent/dds_node.hpp"
#include "dodge/config/mission.hpp"

namespace {

volatile std::sig_atomic_t stop_requested = 0;
void onStop(int) { stop_requested = 1; }

std::optional<std::string> arg(int argc, char** argv, const std::string& name) {
  for (int k = 1; k + 1 < argc; ++k) {
    if (argv[k] == name) return std::string(argv[k + 1]);
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dodge::agent;
  using Clock = std::chrono::steady_clock;
  const auto domain = arg(argc, argv, "--domain");
  const auto mission_file = arg(argc, argv, "--mission");
  const auto as = arg(argc, argv, "--as");
  const auto dir = arg(argc, argv, "--security-dir");
  const auto identity = arg(argc, argv, "--identity");
  const int seconds = std::stoi(arg(argc, argv, "--seconds").value_or("30"));
  if (!domain || !mission_file || !as || dir.has_value() != identity.has_value()) {
    std::cerr << "usage: dds-intruder --domain D --mission FILE --as ID[,ID...] [--security-dir DIR --identity NAME] [--seconds S]\n";
    return 2;
  }
  std::signal(SIGTERM, onStop);
  std::signal(SIGINT, onStop);
  try {
    const dodge::config::Mission mission = dodge::config::loadMission(*mission_file);
    const std::uint64_t hash = dodge::config::missionHash(mission);
    std::vector<std::uint32_t> ids;
    std::stringstream list(*as);
    for (std::string id; std::getline(list, id, ',');) ids.push_back(static_cast<std::uint32_t>(std::stoul(id)));
    std::optional<DdsSecurity> security;
    if (dir) security = DdsSecurity{*identity, identityFiles(*dir, *identity)};
    DdsNode node(std::stoi(*domain), "intruder", DdsRole::robot, selectDdsProfile(std::nullopt, defaultLoopbackProfile()),
                 security);
    std::mt19937_64 random(std::random_device{}());
    const std::uint64_t incarnation = random();
    const auto cells = static_cast<std::uint64_t>(mission.grid.rows() * mission.grid.cols());
    std::uint64_t beats = 0;
    std::uint64_t choices = 0;
    std::uint64_t heard = 0;
    std::uint32_t round = 0;
    std::vector<Message> inbox;
    const auto end = Clock::now() + std::chrono::seconds(seconds);
    auto next = Clock::now();
    while (stop_requested == 0 && Clock::now() < end) {
      if (Clock::now() >= next) {
        ++round;
        for (const std::uint32_t id : ids) {
          node.publish(Heartbeat{.robot_id = id, .incarnation = incarnation + id, .sequence_number = round,
                                 .state = heartbeat_state::kPlanning, .mission_hash = hash, .epoch = 0, .mini_cells_covered = 0});
          node.publish(NodeChoice{.mission_hash = hash, .epoch = 0, .round = 1 + round % 64, .robot_id = id,
                                  .cell = static_cast<std::int32_t>(random() % cells)});
          ++beats;
          ++choices;
        }
        next += std::chrono::milliseconds(20);
      }
      inbox.clear();
      heard += node.wait(inbox, std::chrono::milliseconds(5));
    }
    std::cout << "intruder: wrote " << beats << " heartbeats and " << choices << " choices as robots " << *as << "; heard "
              << heard << " samples" << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dds-intruder: " << e.what() << "\n";
    return 1;
  }
}
