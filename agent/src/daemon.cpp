#include "dodge/agent/daemon.hpp"

#include <unistd.h>

#include <chrono>
#include <ostream>
#include <sstream>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/dds_node.hpp"
#include "dodge/agent/robot.hpp"
#include "dodge/agent/timed_log.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/core/args.hpp"
#include "dodge/core/error.hpp"
#include "dodge/policy/policy_file.hpp"
#include "dodge/route/waypoints.hpp"

namespace dodge::agent {

const char* const kAgentUsage =
    "usage: dodge-agent --mission FILE --id K [--domain D] [--out DIR] [--dds-profile FILE]\n"
    "                   [--threads T]\n"
    "\n"
    "One robot's daemon: joins the fleet of the mission over DDS, plans its subarea with the\n"
    "others (the DODGE policy, rounds in id order), writes its route, drives it (simulated at\n"
    "the mission's speed) and stays until every robot is done.\n"
    "\n"
    "options:\n"
    "  --mission FILE      the mission file every robot of the fleet shares (configs/missions/)\n"
    "  --id K              this robot's id, one of the mission's\n"
    "  --domain D          DDS domain id, 0..232 (default 0); the whole fleet uses the same\n"
    "  --out DIR           where route-<K>.csv goes (default out)\n"
    "  --dds-profile FILE  Fast DDS XML profile (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else\n"
    "                      the loopback-only configs/dds/loopback.xml); configs/dds/lan.xml for a\n"
    "                      fleet on a real network\n"
    "  --threads T         threads per policy decision (default 1); on a 49x49-cell map 2 threads\n"
    "                      take a decision from ~50 to ~28 ms; the plan does not depend on it\n"
    "  --help              this text\n"
    "\n"
    "exit status: 0 done; 1 bad input or DDS failure; 2 bad command line; 3 not every robot of\n"
    "the mission heard within timing.start_timeout_s; 4 declared dead by the fleet (it was\n"
    "silent too long, or restarted), so it took no more cells; 128+N stopped by signal N before\n"
    "the end.\n";

std::optional<AgentOptions> parseAgentArgs(const std::vector<std::string>& argv) {
  const Args args("dodge-agent", argv, {"--mission", "--id", "--domain", "--out", "--dds-profile", "--threads"},
                  {"--help"});
  if (args.has("--help")) return std::nullopt;
  AgentOptions o;
  const auto mission = args.value("--mission");
  if (!mission) throw UsageError("dodge-agent: --mission: expected a mission file, found nothing\nhint: dodge-agent --help");
  o.mission = *mission;
  if (!args.value("--id")) throw UsageError("dodge-agent: --id: expected this robot's id, found nothing");
  o.id = static_cast<int>(args.integer("--id", 0, 19, -1));
  o.domain = static_cast<int>(args.integer("--domain", 0, 232, 0));
  o.out_dir = args.valueOr("--out", "out");
  o.threads = static_cast<int>(args.integer("--threads", 1, 256, 1));
  if (const auto p = args.value("--dds-profile")) o.dds_profile = *p;
  return o;
}

namespace {

std::uint64_t newIncarnation() {
  // Wall-clock nanoseconds: a restarted process (same id) always differs from its earlier self.
  return static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()) ^
         (static_cast<std::uint64_t>(getpid()) << 1);
}

// How long a robot that leaves waits for its last reliable messages to be acknowledged.
constexpr std::chrono::milliseconds kFlushTimeout{2000};

std::string idList(const std::vector<int>& ids) {
  std::string s;
  for (const int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

}  // namespace

int runAgent(const AgentOptions& options, const std::atomic<int>& stop_signal, std::ostream& out) {
  TimedLog log(out);
  const config::Mission mission = config::loadMission(options.mission);
  if (config::findRobot(mission, options.id) == nullptr) {
    throw InputError(mission.source + ": robots: no robot with id " + std::to_string(options.id) +
                     "\nhint: --id must be one of the mission's robot ids");
  }
  const std::uint64_t hash = config::missionHash(mission);
  auto loaded = std::make_shared<const policy::LoadedPolicy>(policy::loadPolicy(mission.policy));
  const std::string me = "robot " + std::to_string(options.id) + ": ";

  const DdsProfileChoice profile = selectDdsProfile(options.dds_profile, defaultLoopbackProfile());
  DdsNode node(options.domain, "dodge-agent " + std::to_string(options.id), DdsRole::robot, profile);
  node.setLogSink([&](std::string_view line) { log.line(me + std::string(line)); });
  const std::uint64_t incarnation = newIncarnation();

  const policy::CoverageEnv start_env = missionReplica(mission, loaded->config.envConfig(false));
  int my_index = 0;
  while (mission.robots[static_cast<std::size_t>(my_index)].id != options.id) ++my_index;
  Robot robot(mission, hash, options.id, incarnation,
              std::make_unique<PolicyChooser>(loaded, start_env, my_index, mission.planning, options.threads), node,
              [&](const policy::CoverageEnv& env, int index) -> std::unique_ptr<ChoicePolicy> {
                return std::make_unique<PolicyChooser>(loaded, env, index, mission.planning, options.threads);
              });
  robot.setLogSink([&](std::string_view line) { log.line(line); });

  std::ostringstream hello;
  hello << me << "mission " << mission.source << " (hash " << std::hex << hash << std::dec << "), "
        << mission.robots.size() << " robots, " << mission.grid.rows() << "x" << mission.grid.cols()
        << " cells; domain " << options.domain << ", " << node.transportSummary() << "; incarnation " << incarnation;
  log.line(hello.str());

  const auto started = Clock::now();
  const auto start_timeout = std::chrono::seconds(mission.timing.start_timeout_s);
  RobotPhase phase = robot.phase();
  std::vector<Message> inbox;
  std::optional<Clock::time_point> finished_at;
  std::optional<std::uint32_t> route_epoch;  // of the route last written
  robot.tick(started);
  while (true) {
    if (const int sig = stop_signal.load(); sig != 0) {
      node.flush(kFlushTimeout);
      robot.leave(Clock::now());
      log.line(me + "stopped by signal " + std::to_string(sig) + " while " + std::string(toString(robot.phase())) +
               "; announced leaving");
      return robot.phase() == RobotPhase::finished ? kExitOk : kExitSignalBase + sig;
    }
    // Wake at least every few milliseconds for heartbeats and driving; a message wakes at once.
    inbox.clear();
    node.wait(inbox, std::chrono::milliseconds(5));
    auto now = Clock::now();
    for (const Message& m : inbox) robot.receive(m, now);
    robot.tick(now);

    if (robot.phase() != phase) {
      phase = robot.phase();
      if (robot.executor() != nullptr && route_epoch != robot.executor()->plan().epoch) {
        const Executor& ex = *robot.executor();
        route_epoch = ex.plan().epoch;
        std::ostringstream planned;
        if (*route_epoch == 0) {
          const double seconds = std::chrono::duration<double>(*robot.planningEnded() - *robot.planningStarted()).count();
          planned << me << "planned in " << seconds << " s: ";
        } else {
          planned << me << "re-planned epoch " << *route_epoch << ": ";
        }
        planned << robot.protocol().appliedTurns() << " turns, " << ex.plan().subarea_cells.size()
                << " cells, route of " << ex.plan().route.size() << " mini-cells; replica digest " << std::hex
                << ex.plan().replica_digest << std::dec << ", peers' digests differing "
                << robot.protocol().digestMismatches();
        log.line(planned.str());
        // Epoch 0's route is route-K.csv; a re-planned one route-K-epochE.csv.
        const std::string suffix = *route_epoch == 0 ? "" : "-epoch" + std::to_string(*route_epoch);
        const auto path = options.out_dir / ("route-" + std::to_string(options.id) + suffix + ".csv");
        std::filesystem::create_directories(options.out_dir);
        const route::RobotRoute routes[] = {{options.id, ex.route()}};
        route::writeRoutesCsvFile(path, mission.grid, routes);
        log.line(me + "route written to " + path.string());
      }
      if (phase != RobotPhase::finished) finished_at.reset();
      if (phase == RobotPhase::dead) {
        node.flush(kFlushTimeout);
        robot.leave(Clock::now());
        log.line(me + "declared dead by the fleet: takes no cells; leaving");
        return kExitDeclaredDead;
      }
      if (phase == RobotPhase::finished) {
        finished_at = now;
        log.line(me + "route driven (" + std::to_string(robot.executor()->covered()) + " mini-cells); dropped messages: " +
                 robot.protocol().rejections().summary() + "; failed writes: " + node.failedWrites() +
                 "; waiting for the fleet to finish");
      }
    }
    if (phase == RobotPhase::joining && now - started > start_timeout) {
      node.flush(kFlushTimeout);
      robot.leave(now);
      log.line(me + "not every robot heard within " + std::to_string(mission.timing.start_timeout_s) +
               " s (timing.start_timeout_s); missing: " + idList(robot.protocol().unheardRobots()) +
               "; dropped messages: " + robot.protocol().rejections().summary());
      return kExitStartTimeout;
    }
    if (finished_at && robot.fleetSettled(now)) {
      // The last progress must reach the monitor before this robot says it leaves.
      if (!node.flush(kFlushTimeout)) log.line(me + "some readers did not acknowledge the last messages in time");
      robot.leave(Clock::now());
      log.line(me + "fleet done; leaving");
      return kExitOk;
    }
  }
}

}  // namespace dodge::agent
