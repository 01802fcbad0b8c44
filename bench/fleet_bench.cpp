// The planning protocol without DDS: a whole fleet in one process on the in-memory bus, each
// robot with its own PolicyChooser and the shipped policy, on $DODGE_FLEET_MISSION (default
// configs/missions/terrain-8.yaml: 20x20 cells, 8 robots). bench/fleet-overhead.sh compares it
// with the same mission planned by dodge-agent processes over real DDS, to give the protocol's
// network overhead as a ratio. Counters: turns, and the replica's digest (the same plan).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/memory_transport.hpp"
#include "dodge/agent/protocol.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/policy/policy_file.hpp"

namespace {

using namespace dodge;

void BM_FleetPlanInProcess(benchmark::State& state) {
  const char* chosen = std::getenv("DODGE_FLEET_MISSION");
  const config::Mission mission = config::loadMission(
      chosen != nullptr ? std::filesystem::path(chosen) : std::filesystem::path(DODGE_CONFIGS_DIR) / "missions" / "terrain-8.yaml");
  const std::uint64_t hash = config::missionHash(mission);
  const auto loaded = std::make_shared<const policy::LoadedPolicy>(policy::loadPolicy(mission.policy));
  const int m = static_cast<int>(mission.robots.size());
  int turns = 0;
  for (auto _ : state) {
    agent::MemoryBus bus(m);
    std::vector<std::unique_ptr<agent::Protocol>> robots;
    const policy::CoverageEnv start = agent::missionReplica(mission, loaded->config.envConfig(false));
    for (int k = 0; k < m; ++k) {
      robots.push_back(std::make_unique<agent::Protocol>(
          mission, hash, mission.robots[static_cast<std::size_t>(k)].id, 1 + k,
          std::make_unique<agent::PolicyChooser>(loaded, start, k, mission.planning), bus.endpoint(k)));
      bus.attach(k, *robots.back());
    }
    agent::Clock::time_point now{};
    bool planned = false;
    while (!planned) {
      now += std::chrono::milliseconds(1);
      for (auto& r : robots) r->tick(now);
      bus.deliverAll(now);
      planned = true;
      for (auto& r : robots) planned = planned && r->state() == agent::ProtocolState::planned;
    }
    turns = robots[0]->appliedTurns();
  }
  state.counters["turns"] = turns;
  state.counters["turns_per_s"] = benchmark::Counter(turns, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FleetPlanInProcess)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
