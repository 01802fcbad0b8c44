#pragma once
// One robot of the fleet, whole: the planning protocol (protocol.hpp) and then the execution of
// its route (executor.hpp), fed with messages and time by its owner (the daemon's DDS loop, or
// an in-memory bus in tests), from one thread. Phases:
//   joining -> planning -> executing (driving the STC route) -> finished (route driven).
// A finished robot keeps beating "done" until every peer is done, has left or has fallen
// silent (fleetSettled), so that a peer still applying the last choices gets them reliably
// before this robot's writers go away.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/executor.hpp"
#include "dodge/agent/messages.hpp"
#include "dodge/agent/protocol.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/config/mission.hpp"

namespace dodge::agent {

enum class RobotPhase { joining, planning, executing, finished };
std::string_view toString(RobotPhase phase);

class Robot {
 public:
  // As Protocol's constructor (same throws); `mission` and `transport` must outlive the robot.
  Robot(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
        std::unique_ptr<ChoicePolicy> chooser, Transport& transport);

  // Hands a received message to the part that handles it; Plan and Progress of peers are not
  // needed for planning once and are ignored (the monitor reads them).
  void receive(const Message& message, Clock::time_point now);
  // Heartbeats, this robot's turns, and once planned: the route built, Plan published, driving.
  void tick(Clock::time_point now);
  // Where the protocol's log lines go.
  void setLogSink(std::function<void(std::string_view)> sink) { protocol_.setLogSink(std::move(sink)); }
  // Announces that this robot leaves (a heartbeat with state leaving).
  void leave(Clock::time_point now) { protocol_.leave(now); }

  RobotPhase phase() const;
  const Protocol& protocol() const { return protocol_; }
  // The route and its progress, once planning has ended.
  const Executor* executor() const { return executor_ ? &*executor_ : nullptr; }
  // When planning started (every robot heard) and ended (full coverage on the replica).
  std::optional<Clock::time_point> planningStarted() const { return planning_started_; }
  std::optional<Clock::time_point> planningEnded() const { return planning_ended_; }
  // Every peer's latest heartbeat says done or leaving, or it has been silent for
  // timing.dead_after_ms: nobody needs this robot any more.
  bool fleetSettled(Clock::time_point now) const;

 private:
  void stamp(Clock::time_point now);

  const config::Mission* mission_;
  std::uint64_t mission_hash_;
  int my_id_;
  Transport* transport_;
  Protocol protocol_;
  std::optional<Executor> executor_;
  std::optional<Clock::time_point> planning_started_;
  std::optional<Clock::time_point> planning_ended_;
};

}  // namespace dodge::agent
