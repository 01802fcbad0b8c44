#pragma once
// One robot of the fleet, wired together from its parts and fed with messages and time by its
// owner (the daemon's DDS loop, or an in-memory bus in tests), from one thread:
//   Protocol           the planning rounds (protocol.hpp)
//   FailureDetector    dead peers (failure_detector.hpp)
//   ReplanCoordinator  the re-planning agreement after deaths (replan_coordinator.hpp)
//   PlanRecorder       each epoch's plan into the fleet's ledger (plan_recorder.hpp)
//   Executor           driving this robot's STC route (executor.hpp)
// A finished robot keeps beating "done" until every peer is done, has left or has fallen
// silent (fleetSettled), so that a peer still applying the last choices gets them reliably
// before this robot's writers go away, and so that it can take part in a late re-plan.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/executor.hpp"
#include "dodge/agent/failure_detector.hpp"
#include "dodge/agent/messages.hpp"
#include "dodge/agent/plan_recorder.hpp"
#include "dodge/agent/protocol.hpp"
#include "dodge/agent/replan.hpp"
#include "dodge/agent/replan_coordinator.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/config/mission.hpp"

namespace dodge::agent {

// A robot's phase, changed only by the transitions below (as nav2's lifecycle nodes are):
//   joining --fleet_heard--> planning --route_started--> executing --route_driven--> finished
//   any but dead --replan--> replanning (acked a death, or takes part in a re-planned epoch)
//   replanning --route_started--> executing (this robot's route of the re-planned epoch)
//   replanning --resumed--> executing or finished (a commit it takes no part in)
//   any --declared_dead--> dead (the fleet holds it dead: it takes no cells and stops)
enum class RobotPhase { joining, planning, executing, finished, replanning, dead };
enum class RobotTransition { fleet_heard, route_started, route_driven, replan, resumed, declared_dead };
std::string_view toString(RobotPhase phase);
std::string_view toString(RobotTransition transition);

// The phase after `transition` from `from`, where `route_done` says whether the route being
// driven is driven to its end and `has_route` whether there is one; nothing when `transition`
// does not apply in `from`.
std::optional<RobotPhase> nextPhase(RobotPhase from, RobotTransition transition, bool has_route, bool route_done);

class Robot final : private LocalRobot {
 public:
  // As Protocol's constructor (same throws); `mission` and `transport` must outlive the robot.
  // `make_chooser` makes this robot's choice policy for each re-planning epoch it takes part in;
  // without one, re-planning uses FirstCandidateChooser (tests).
  Robot(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
        std::unique_ptr<ChoicePolicy> chooser, Transport& transport, ChooserFactory make_chooser = {});
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  // Hands a received message to the part that handles it. Plans are the monitor's business:
  // a robot's owner need not deliver them, and they change nothing here.
  void receive(const Message& message, Clock::time_point now);
  // Heartbeats, dead-peer detection, this robot's turns, and once planned: the route built,
  // Plan published, driving.
  void tick(Clock::time_point now);
  // Announces that this robot leaves (a heartbeat with state leaving).
  void leave(Clock::time_point now) { protocol_.leave(now); }
  // Where the log lines go.
  void setLogSink(std::function<void(std::string_view)> sink);

  RobotPhase phase() const { return phase_; }
  const Protocol& protocol() const { return protocol_; }
  const FleetLedger& ledger() const { return ledger_; }
  const ReplanCoordinator& coordinator() const { return coordinator_; }
  // The route being driven and its progress, once this robot has planned.
  const Executor* executor() const { return executor_ ? &*executor_ : nullptr; }
  // When planning of epoch 0 started (every robot heard) and ended (full coverage on the replica).
  std::optional<Clock::time_point> planningStarted() const { return planning_started_; }
  std::optional<Clock::time_point> planningEnded() const { return planning_ended_; }
  // Every peer's latest heartbeat says done or leaving, or it has been silent for
  // timing.dead_after_ms, and no re-plan is under way: nobody needs this robot any more.
  bool fleetSettled(Clock::time_point now) const;
  // Mission indices of the robots this robot holds dead, and the latest committed epoch.
  const std::vector<int>& deadRobots() const { return coordinator_.dead(); }
  std::uint32_t committedEpoch() const { return coordinator_.committedEpoch(); }
  // When this robot declared each dead robot dead (by mission index), for latency reports.
  const std::map<int, Clock::time_point>& declaredAt() const { return coordinator_.declaredAt(); }

 private:
  // What a message or tick may have ended: joining (planning begins), an epoch's planning (its
  // plan recorded, this robot's route started).
  void afterProtocolStep(Clock::time_point now);
  void onHeartbeat(const Heartbeat& message, Clock::time_point now);
  void detectDeaths(Clock::time_point now);
  void drive(Clock::time_point now);
  void transition(RobotTransition t);
  void log(const std::string& line) const;

  // LocalRobot, for the coordinator.
  const EpochProblem& problem() const override { return protocol_.problem(); }
  bool planned() const override { return protocol_.state() == ProtocolState::planned; }
  std::vector<std::pair<int, int>> appliedLog() const override { return protocol_.appliedLog(); }
  bool planningBegan() const override { return planning_started_.has_value(); }
  bool hasPlan() const override { return recorder_.recordedAny(); }
  RouteCut routeCut() const override;
  void stopDriving(Clock::time_point now) override;
  void resumeDriving(Clock::time_point now) override;
  void stopForGood(Clock::time_point now) override;
  void startEpoch(EpochProblem problem) override;

  const config::Mission* mission_;
  std::uint64_t mission_hash_;
  int my_id_;
  int my_index_;  // in the mission
  Transport* transport_;
  Protocol protocol_;
  ChooserFactory make_chooser_;
  FleetLedger ledger_;
  PlanRecorder recorder_;
  FailureDetector detector_;
  ReplanCoordinator coordinator_;
  std::optional<Executor> executor_;
  RobotPhase phase_ = RobotPhase::joining;
  std::optional<Clock::time_point> planning_started_;
  std::optional<Clock::time_point> planning_ended_;
  std::function<void(std::string_view)> log_;
};

}  // namespace dodge::agent
