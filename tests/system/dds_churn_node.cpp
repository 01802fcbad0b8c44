// One DDS participant for the kill drill (churn_test.cpp): a DdsNode in the robot role, with
// the profile dodge-agent would use, that keeps every kind of traffic a daemon has going:
// heartbeats (best effort) every 20 ms, progress (reliable, keep last) every 5 ms and choices
// (reliable, keep all) every 20 ms. It prints one line when it is up and one the first time it
// hears each incarnation of every other node, so the drill can tell who discovered whom:
//   up ID INCARNATION
//   heard ID INCARNATION
// It runs until SIGTERM or SIGINT (exit 0) or --seconds have passed (exit 0).
//
//   dds-churn-node --domain D --id K [--seconds S]

#include <csignal>
#include <cstdlib>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "dodge/agent/dds_node.hpp"

namespace {

volatile std::sig_atomic_t stop_requested = 0;
void onStop(int) { stop_requested = 1; }

int intArg(int argc, char** argv, const std::string& name, int fallback) {
  for (int k = 1; k + 1 < argc; ++k) {
    if (argv[k] == name) return std::stoi(argv[k + 1]);
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dodge::agent;
  using Clock = std::chrono::steady_clock;
  const int domain = intArg(argc, argv, "--domain", -1);
  const int id = intArg(argc, argv, "--id", -1);
  const int seconds = intArg(argc, argv, "--seconds", 600);
  if (domain < 0 || id < 0) {
    std::cerr << "usage: dds-churn-node --domain D --id K [--seconds S]\n";
    return 2;
  }
  std::signal(SIGTERM, onStop);
  std::signal(SIGINT, onStop);
  try {
    DdsNode node(domain, "churn " + std::to_string(id), DdsRole::robot,
                 selectDdsProfile(std::nullopt, defaultLoopbackProfile()));
    const std::uint64_t incarnation = std::random_device{}() | (std::uint64_t{std::random_device{}()} << 32);
    std::cout << "up " << id << " " << incarnation << std::endl;

    std::set<std::pair<std::uint32_t, std::uint64_t>> heard;
    std::vector<Message> inbox;
    const auto end = Clock::now() + std::chrono::seconds(seconds);
    auto next_beat = Clock::now();
    auto next_choice = Clock::now();
    std::uint64_t sequence = 0;
    std::uint32_t round = 0;
    while (stop_requested == 0 && Clock::now() < end) {
      const auto now = Clock::now();
      if (now >= next_beat) {
        node.publish(Heartbeat{.robot_id = static_cast<std::uint32_t>(id), .incarnation = incarnation,
                               .sequence_number = ++sequence});
        next_beat = now + std::chrono::milliseconds(20);
      }
      if (now >= next_choice) {
        node.publish(NodeChoice{.mission_hash = incarnation, .epoch = 0, .round = ++round,
                                .robot_id = static_cast<std::uint32_t>(id),
                                .cell = static_cast<std::int32_t>(round % 400)});
        next_choice = now + std::chrono::milliseconds(20);
      }
      node.publish(Progress{.mission_hash = incarnation, .robot_id = static_cast<std::uint32_t>(id),
                            .mini_cells_covered = static_cast<std::uint32_t>(sequence), .current = {}});
      inbox.clear();
      node.wait(inbox, std::chrono::milliseconds(5));
      for (const Message& m : inbox) {
        if (const auto* beat = std::get_if<Heartbeat>(&m)) {
          if (heard.insert({beat->robot_id, beat->incarnation}).second) {
            std::cout << "heard " << beat->robot_id << " " << beat->incarnation << std::endl;
          }
        }
      }
    }
    node.flush(std::chrono::milliseconds(500));
    // Ends without deleting the participant: Fast DDS 2.9 hung deleting a reliable writer with a
    // long history (the event thread looping in StatefulWriter::add_gaps_for_holes_in_history_
    // with the writer's lock, the deleting thread waiting for it) in about 1 of 3 drills, after 50
    // restarts of a peer whose readers never acknowledged. What was written is flushed above;
    // the drill is about kills and restarts, the peers see this one's lease end.
    std::cout.flush();
    std::_Exit(0);
  } catch (const std::exception& e) {
    std::cerr << "dds-churn-node: " << e.what() << "\n";
    return 1;
  }
}
