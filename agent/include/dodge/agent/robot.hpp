#pragma once
// One robot of the fleet, whole: the planning protocol (protocol.hpp), the execution of its route
// (executor.hpp), dead-peer detection and re-planning after deaths (replan.hpp), fed with
// messages and time by its owner (the daemon's DDS loop, or an in-memory bus in tests), from one
// thread. Phases:
//   joining -> planning -> executing (driving its STC route) -> finished (route driven),
// with replanning (stopped, waiting for a commit, or planning a later epoch) whenever a peer
// dies, and dead when the fleet has declared this robot dead (it takes no cells and stops).
// A finished robot keeps beating "done" until every peer is done, has left or has fallen
// silent (fleetSettled), so that a peer still applying the last choices gets them reliably
// before this robot's writers go away, and so that it can take part in a late re-plan.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/executor.hpp"
#include "dodge/agent/messages.hpp"
#include "dodge/agent/protocol.hpp"
#include "dodge/agent/replan.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/config/mission.hpp"

namespace dodge::agent {

enum class RobotPhase { joining, planning, executing, finished, replanning, dead };
std::string_view toString(RobotPhase phase);

class Robot {
 public:
  // As Protocol's constructor (same throws); `mission` and `transport` must outlive the robot.
  // `make_chooser` makes this robot's choice policy for each re-planning epoch it takes part in;
  // without one, re-planning uses FirstCandidateChooser (tests).
  Robot(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
        std::unique_ptr<ChoicePolicy> chooser, Transport& transport, ChooserFactory make_chooser = {});

  // Hands a received message to the part that handles it.
  void receive(const Message& message, Clock::time_point now);
  // Heartbeats, dead-peer detection, this robot's turns, and once planned: the route built,
  // Plan published, driving.
  void tick(Clock::time_point now);
  // Announces that this robot leaves (a heartbeat with state leaving).
  void leave(Clock::time_point now) { protocol_.leave(now); }
  // Where the log lines go.
  void setLogSink(std::function<void(std::string_view)> sink);

  RobotPhase phase() const;
  const Protocol& protocol() const { return protocol_; }
  const FleetLedger& ledger() const { return ledger_; }
  // The route being driven and its progress, once this robot has planned.
  const Executor* executor() const { return executor_ ? &*executor_ : nullptr; }
  // When planning of epoch 0 started (every robot heard) and ended (full coverage on the replica).
  std::optional<Clock::time_point> planningStarted() const { return planning_started_; }
  std::optional<Clock::time_point> planningEnded() const { return planning_ended_; }
  // Every peer's latest heartbeat says done or leaving, or it has been silent for
  // timing.dead_after_ms, and no re-plan is under way: nobody needs this robot any more.
  bool fleetSettled(Clock::time_point now) const;
  // Mission indices of the robots this robot holds dead, and the latest committed epoch.
  const std::vector<int>& deadRobots() const { return dead_; }
  std::uint32_t committedEpoch() const { return committed_epoch_; }
  // When this robot declared each dead robot dead (by mission index), for latency reports.
  const std::map<int, Clock::time_point>& declaredAt() const { return declared_at_; }

 private:
  void stamp(Clock::time_point now);
  void onHeartbeat(const Heartbeat& message, Clock::time_point now);
  void onProgress(const Progress& message);
  void onAck(const ReplanAck& message, Clock::time_point now);
  void onCommit(const ReplanCommit& message, Clock::time_point now);
  // Adds mission indices to the dead set; true when it grew.
  bool addDead(const std::vector<int>& indices, Clock::time_point now, const char* why);
  bool isDead(int index) const;
  std::vector<std::uint32_t> deadIds() const;
  // Whether the dead set holds a robot whose route, as this robot knows it, is not finished.
  bool replanNeeded() const;
  void sendAck(Clock::time_point now);
  void tryCommit(Clock::time_point now);
  void applyCommit(const ReplanCommit& commit, Clock::time_point now);
  void log(const std::string& line) const;

  const config::Mission* mission_;
  std::uint64_t mission_hash_;
  int my_id_;
  int my_index_;  // in the mission
  Transport* transport_;
  Protocol protocol_;
  ChooserFactory make_chooser_;
  FleetLedger ledger_;
  std::optional<Executor> executor_;
  std::uint32_t recorded_epoch_ = 0;  // epochs whose plans are in the ledger: < this, or all when planned
  bool recorded_any_ = false;
  std::optional<Clock::time_point> planning_started_;
  std::optional<Clock::time_point> planning_ended_;
  // Dead-peer detection and agreement.
  std::vector<int> dead_;                       // mission indices, ascending
  std::map<int, Clock::time_point> declared_at_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> last_progress_;  // by mission index: (epoch, steps)
  std::uint32_t committed_epoch_ = 0;
  bool stopped_ = false;                         // acked, waiting for the commit
  std::vector<int> acked_dead_;                  // the dead set of this robot's latest ack
  std::map<std::uint32_t, ReplanAck> acks_;      // by robot id: the latest ack for committed_epoch_ + 1
  std::map<std::uint32_t, ReplanCommit> held_commits_;  // later than committed_epoch_ + 1
  ReplanCommit last_commit_;
  // For a commit that loses to another for the same epoch: the state before it.
  struct BeforeCommit {
    FleetLedger ledger;
    EpochProblem problem;
    std::vector<std::pair<int, int>> log;
  };
  std::optional<BeforeCommit> before_last_commit_;
  bool told_dead_ = false;
  std::optional<Clock::time_point> last_tick_;
  Clock::time_point grace_until_{};
  std::function<void(std::string_view)> log_;
};

}  // namespace dodge::agent
