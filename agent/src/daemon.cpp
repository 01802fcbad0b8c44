#include "dodge/agent/daemon.hpp"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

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
    "                   [--threads T] [--frame-id ID]\n"
    "\n"
    "One robot's daemon: joins the fleet of the mission over DDS, plans its subarea with the\n"
    "others (the DODGE policy, in rounds), writes its route, drives it (simulated at\n"
    "the mission's speed) and stays until every robot is done. Each route is also published as a\n"
    "ROS 2 nav_msgs/msg/Path on /dodge/robot_K/path (DDS topic rt/dodge/robot_K/path).\n"
    "\n"
    "options:\n"
    "  --mission FILE      the mission file every robot of the fleet shares (configs/missions/)\n"
    "  --id K              this robot's id, one of the mission's\n"
    "  --domain D          DDS domain id, 0..232 (default 0); the whole fleet uses the same\n"
    "  --out DIR           where route-<K>.csv goes (default out)\n"
    "  --frame-id ID       frame of the published path's poses (default map): the map's world frame\n"
    "  --dds-profile FILE  Fast DDS XML profile (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else\n"
    "                      the loopback-only configs/dds/loopback.xml); configs/dds/lan.xml for a\n"
    "                      fleet on a real network\n"
    "  --threads T         threads per policy decision (default 1); on a 49x49-cell map 2 threads\n"
    "                      take a decision from ~50 to ~28 ms; the plan does not depend on it\n"
    "  --help              this text\n"
    "\n"
    "exit status: 0 done; 1 bad input or DDS failure; 2 bad command line; 3 not every robot of\n"
    "the mission heard within timing.start_timeout_s; 4 declared dead by the fleet (it was\n"
    "silent too long, or restarted), so it took no more cells; 70 internal error; 128+N stopped\n"
    "by signal N before the end.\n";

std::optional<AgentOptions> parseAgentArgs(const std::vector<std::string>& argv) {
  const Args args("dodge-agent", argv, {"--mission", "--id", "--domain", "--out", "--dds-profile", "--threads", "--frame-id"},
                  {"--help"});
  if (args.has("--help")) return std::nullopt;
  AgentOptions o;
  const auto mission = args.value("--mission");
  if (!mission) throw UsageError("dodge-agent: --mission: expected a mission file, found nothing\nhint: dodge-agent --help");
  o.mission = *mission;
  if (!args.value("--id")) throw UsageError("dodge-agent: --id: expected this robot's id, found nothing");
  // The range the policy allows (its C_l) is checked once the policy is loaded.
  o.id = static_cast<int>(args.integer("--id", 0, std::numeric_limits<int>::max(), -1));
  o.domain = static_cast<int>(args.integer("--domain", 0, 232, 0));
  o.out_dir = args.valueOr("--out", "out");
  o.threads = static_cast<int>(args.integer("--threads", 1, 256, 1));
  o.frame_id = args.valueOr("--frame-id", "map");
  if (o.frame_id.empty()) throw UsageError("dodge-agent: --frame-id: expected a frame name, found nothing");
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
// How long a joining robot stays unheard while its choices are not matched with every peer
// (DdsNode::holdJoiningHeartbeatsUntilMatched), at most a third of timing.start_timeout_s. Fast
// DDS repairs a lost discovery sample about once a second: with 10% loss robots matched after
// about 1.2, 2.2 or 3.2 s, and at 3 s one to three robots of eight gave up in 4 of 4 runs, and the
// fleet then waited 0.7-1.8 s mid-plan for one of their first choices.
constexpr std::chrono::milliseconds kJoinHoldLimit{10000};

std::chrono::milliseconds joinHoldLimit(const config::Mission& mission) {
  return std::min(kJoinHoldLimit, std::chrono::milliseconds(mission.timing.start_timeout_s * 1000 / 3));
}

std::string idList(const std::vector<int>& ids) {
  std::string s;
  for (const int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

}  // namespace

namespace {

// One daemon's run: the mission, policy and DDS node it was started with, the robot wired to
// them, and the steps of its loop. runAgent below drives it.
class AgentRun {
 public:
  AgentRun(const AgentOptions& options, TimedLog& log)
      : options_(options),
        log_(log),
        mission_(config::loadMission(options.mission)),
        hash_(config::missionHash(mission_)),
        loaded_(loadChecked(mission_, options.id)),
        me_("robot " + std::to_string(options.id) + ": "),
        node_(options.domain, "dodge-agent " + std::to_string(options.id), DdsRole::robot,
              selectDdsProfile(options.dds_profile, defaultLoopbackProfile()),
              ddsSecurity(mission_.security_dir, robotIdentity(static_cast<std::uint32_t>(options.id)))),
        incarnation_(newIncarnation()),
        robot_(mission_, hash_, options.id, incarnation_,
               std::make_unique<PolicyChooser>(loaded_, missionReplica(mission_, loaded_->config.envConfig(false)),
                                               indexOf(mission_, options.id), mission_.planning, options.threads),
               node_, [this](const policy::CoverageEnv& env, int index) -> std::unique_ptr<ChoicePolicy> {
                 return std::make_unique<PolicyChooser>(loaded_, env, index, mission_.planning, options_.threads);
               }) {
    node_.setLogSink([this](std::string_view line) { log_.line(me_ + std::string(line)); });
    node_.keepBeating(std::chrono::milliseconds(mission_.timing.heartbeat_period_ms),
                      std::chrono::milliseconds(10 * mission_.timing.dead_after_ms));
    node_.holdJoiningHeartbeatsUntilMatched(static_cast<int>(mission_.robots.size()) - 1, joinHoldLimit(mission_));
    robot_.setLogSink([this](std::string_view line) { log_.line(line); });
    std::ostringstream hello;
    hello << me_ << "mission " << mission_.source << " (hash " << std::hex << hash_ << std::dec << "), "
          << mission_.robots.size() << " robots, " << mission_.grid.rows() << "x" << mission_.grid.cols()
          << " cells; domain " << options.domain << ", " << node_.transportSummary() << "; incarnation "
          << incarnation_;
    log_.line(hello.str());
    if (!mission_.unreachable.empty()) {
      int cells = 0;
      for (const auto& r : mission_.unreachable) cells += r.cells;
      log_.line(me_ + std::to_string(cells) + " free cells in " + std::to_string(mission_.unreachable.size()) +
                " regions of the map cannot be reached from any start: left out of the plan");
    }
  }

  // Until the mission ends for this robot; returns its exit status.
  int run(const std::atomic<int>& stop_signal) {
    const auto started = Clock::now();
    phase_ = robot_.phase();
    robot_.tick(started);
    while (true) {
      if (const int sig = stop_signal.load(); sig != 0) return stopBySignal(sig);
      // Wake at least every few milliseconds for heartbeats and driving; a message wakes at once.
      inbox_.clear();
      node_.wait(inbox_, std::chrono::milliseconds(5));
      const auto now = Clock::now();
      for (const Message& m : inbox_) robot_.receive(m, now);
      robot_.tick(now);
      if (!logged_hold_ && node_.holdOver()) {
        logged_hold_ = true;
        log_.line(me_ + "heartbeats held " + std::to_string(node_.heldBeats()) + " times until " +
                  (node_.matchedAllPeers() ? "the choices topic was matched with every peer"
                                           : "the limit (" + std::to_string(joinHoldLimit(mission_).count()) + " ms) without every peer matched"));
      }
      if (robot_.phase() != phase_) {
        if (const auto status = onPhaseChange(now)) return *status;
      }
      if (phase_ == RobotPhase::joining && now - started > std::chrono::seconds(mission_.timing.start_timeout_s)) {
        return startTimedOut(now);
      }
      if (finished_at_ && robot_.fleetSettled(now)) return fleetDone();
      logRefusals(now, false);
    }
  }

 private:
  static std::shared_ptr<const policy::LoadedPolicy> loadChecked(const config::Mission& mission, int id) {
    if (config::findRobot(mission, id) == nullptr) {
      throw InputError(mission.source + ": robots: no robot with id " + std::to_string(id) +
                       "\nhint: --id must be one of the mission's robot ids");
    }
    auto loaded = std::make_shared<const policy::LoadedPolicy>(policy::loadPolicy(mission.policy));
    if (id >= loaded->config.max_robots) {
      throw InputError(loaded->source + ": the policy handles robot ids 0.." + std::to_string(loaded->config.max_robots - 1) +
                       " (C_l), found --id " + std::to_string(id) +
                       "\nhint: give the robot a smaller id in the mission, or use a policy trained for more robots");
    }
    return loaded;
  }

  static int indexOf(const config::Mission& mission, int id) {
    int index = 0;
    while (mission.robots[static_cast<std::size_t>(index)].id != id) ++index;
    return index;
  }

  // What security refused, when it has changed: at most once a second, and at the end (`last`).
  void logRefusals(Clock::time_point now, bool last) {
    if (!mission_.security_dir || (!last && now - refusals_logged_at_ < std::chrono::seconds(1))) return;
    const SecurityRefusals r = node_.securityRefusals();
    if (!last && r.participants == refused_.participants && r.messages == refused_.messages) return;
    refused_ = r;
    refusals_logged_at_ = now;
    log_.line(me_ + "security refused " + std::to_string(r.participants) + " participants (authentication failed) and " +
              r.messages_by_topic + " messages that spoke for another robot");
  }

  int stopBySignal(int sig) {
    logRefusals(Clock::now(), true);
    node_.flush(kFlushTimeout);
    robot_.leave(Clock::now());
    log_.line(me_ + "stopped by signal " + std::to_string(sig) + " while " + std::string(toString(robot_.phase())) +
              "; announced leaving");
    return robot_.phase() == RobotPhase::finished ? exit_status::kOk : exit_status::kSignalBase + sig;
  }

  // A new route is logged and written; death and the end of the route are acted on. Returns the
  // exit status when the run ends here.
  std::optional<int> onPhaseChange(Clock::time_point now) {
    phase_ = robot_.phase();
    if (phase_ == RobotPhase::planning && !logged_matching_) {
      // Heard (heartbeats) is not matched: on a lossy network the choices endpoints of some peers
      // may still be in discovery, and their first choices wait for it.
      logged_matching_ = true;
      log_.line(me_ + "planning with the choices of " + std::to_string(node_.matchedChoiceWriters() - 1) + " of " +
                std::to_string(mission_.robots.size() - 1) + " peers matched");
    }
    if (robot_.executor() != nullptr && route_epoch_ != robot_.executor()->plan().epoch) writeRoute();
    if (phase_ != RobotPhase::finished) finished_at_.reset();
    if (phase_ == RobotPhase::dead) {
      node_.flush(kFlushTimeout);
      robot_.leave(Clock::now());
      log_.line(me_ + "declared dead by the fleet: takes no cells; leaving");
      return exit_status::kDeclaredDead;
    }
    if (phase_ == RobotPhase::finished) {
      finished_at_ = now;
      log_.line(me_ + "route driven (" + std::to_string(robot_.executor()->covered()) + " mini-cells); dropped messages: " +
                robot_.protocol().rejections().summary() + "; failed writes: " + node_.failedWrites() +
                "; heartbeats written while busy: " + std::to_string(node_.beaconBeats()) +
                "; waiting for the fleet to finish");
    }
    return std::nullopt;
  }

  void writeRoute() {
    const Executor& ex = *robot_.executor();
    route_epoch_ = ex.plan().epoch;
    std::ostringstream planned;
    if (*route_epoch_ == 0) {
      const double seconds = std::chrono::duration<double>(*robot_.planningEnded() - *robot_.planningStarted()).count();
      planned << me_ << "planned in " << seconds << " s: ";
    } else {
      planned << me_ << "re-planned epoch " << *route_epoch_ << ": ";
    }
    planned << robot_.protocol().appliedTurns() << " turns, " << ex.plan().subarea_cells.size() << " cells, route of "
            << ex.plan().route.size() << " mini-cells; replica digest " << std::hex << ex.plan().replica_digest << std::dec
            << ", peers' digests differing " << robot_.protocol().digestMismatches();
    log_.line(planned.str());
    // Epoch 0's route is route-K.csv; a re-planned one route-K-epochE.csv.
    const std::string suffix = *route_epoch_ == 0 ? "" : "-epoch" + std::to_string(*route_epoch_);
    const auto path = options_.out_dir / ("route-" + std::to_string(options_.id) + suffix + ".csv");
    std::filesystem::create_directories(options_.out_dir);
    const route::RobotRoute routes[] = {{options_.id, ex.route()}};
    route::writeRoutesCsvFile(path, mission_.grid, routes);
    log_.line(me_ + "route written to " + path.string());
    publishPath(ex.route());
  }

  // The route for ROS 2 tools and a navigation stack on the robot (nav_msgs/msg/Path).
  void publishPath(const route::Route& route) {
    RoutePath path;
    path.robot_id = static_cast<std::uint32_t>(options_.id);
    path.frame_id = options_.frame_id;
    path.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    for (const route::PathPose& p : route::pathPoses(mission_.grid, route)) path.poses.push_back({p.position.x, p.position.y, p.yaw});
    node_.publish(path);
  }

  int startTimedOut(Clock::time_point now) {
    node_.flush(kFlushTimeout);
    robot_.leave(now);
    logRefusals(now, true);
    log_.line(me_ + "not every robot heard within " + std::to_string(mission_.timing.start_timeout_s) +
              " s (timing.start_timeout_s); missing: " + idList(robot_.protocol().unheardRobots()) +
              "; dropped messages: " + robot_.protocol().rejections().summary());
    return exit_status::kStartTimeout;
  }

  int fleetDone() {
    // The last progress must reach the monitor before this robot says it leaves.
    if (!node_.flush(kFlushTimeout)) log_.line(me_ + "some readers did not acknowledge the last messages in time");
    robot_.leave(Clock::now());
    logRefusals(Clock::now(), true);
    log_.line(me_ + "fleet done; leaving");
    return exit_status::kOk;
  }

  const AgentOptions& options_;
  TimedLog& log_;
  const config::Mission mission_;
  const std::uint64_t hash_;
  const std::shared_ptr<const policy::LoadedPolicy> loaded_;
  const std::string me_;
  DdsNode node_;
  const std::uint64_t incarnation_;
  Robot robot_;
  RobotPhase phase_{};
  std::vector<Message> inbox_;
  std::optional<Clock::time_point> finished_at_;
  std::optional<std::uint32_t> route_epoch_;  // of the route last written
  bool logged_matching_ = false;
  bool logged_hold_ = false;
  SecurityRefusals refused_;  // as last logged
  Clock::time_point refusals_logged_at_{};
};

// How long the DDS teardown may take once the run is over. Fast DDS 2.9 sometimes never finishes
// deleting a participant: the event thread loops in StatefulWriter::add_gaps_for_holes_in_history_
// holding the writer's lock while the deleting thread waits for it (seen with gdb in
// dds-churn-node, and as a robot declared dead in a split drill that logged "leaving" and was
// still running 16 s later). Everything that matters is done by then: routes written, the last
// reliable messages flushed, leaving announced; peers see the lease end instead.
constexpr std::chrono::milliseconds kTeardownLimit{3000};

// Ends the process with `status` when it is not cancelled within `limit`.
class TeardownWatchdog {
 public:
  TeardownWatchdog(std::chrono::milliseconds limit, int status, TimedLog& log, std::string me)
      : thread_([this, limit, status, &log, me = std::move(me)] {
          std::unique_lock lock(mutex_);
          if (wake_.wait_for(lock, limit, [this] { return done_; })) return;
          log.line(me + "DDS teardown not finished after " + std::to_string(limit.count()) +
                   " ms (a Fast DDS 2.9 hang deleting a writer); exiting without it");
          std::_Exit(status);
        }) {}
  TeardownWatchdog(const TeardownWatchdog&) = delete;
  TeardownWatchdog& operator=(const TeardownWatchdog&) = delete;
  ~TeardownWatchdog() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  // last: started once the members it uses exist
};

}  // namespace

int runAgent(const AgentOptions& options, const std::atomic<int>& stop_signal, std::ostream& out) {
  TimedLog log(out);
  auto run = std::make_unique<AgentRun>(options, log);
  const int status = run->run(stop_signal);
  TeardownWatchdog watchdog(kTeardownLimit, status, log, "robot " + std::to_string(options.id) + ": ");
  run.reset();
  return status;
}

}  // namespace dodge::agent
