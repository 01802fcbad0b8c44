#include "dodge/agent/robot.hpp"

#include <type_traits>
#include <variant>

namespace dodge::agent {

std::string_view toString(RobotPhase phase) {
  switch (phase) {
    case RobotPhase::joining: return "joining";
    case RobotPhase::planning: return "planning";
    case RobotPhase::executing: return "executing";
    case RobotPhase::finished: return "finished";
  }
  return "?";
}

Robot::Robot(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
             std::unique_ptr<ChoicePolicy> chooser, Transport& transport)
    : mission_(&mission),
      mission_hash_(mission_hash),
      my_id_(my_id),
      transport_(&transport),
      protocol_(mission, mission_hash, my_id, incarnation, std::move(chooser), transport) {}

void Robot::receive(const Message& message, Clock::time_point now) {
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, Heartbeat>) protocol_.onHeartbeat(m, now);
        else if constexpr (std::is_same_v<M, NodeChoice>) protocol_.onChoice(m, now);
        else if constexpr (std::is_same_v<M, ReplicaDigest>) protocol_.onDigest(m, now);
      },
      message);
  stamp(now);
}

void Robot::tick(Clock::time_point now) {
  protocol_.tick(now);
  stamp(now);
  if (executor_) {
    const bool was_finished = executor_->finished();
    executor_->tick(*transport_, now);
    protocol_.setActivity(executor_->finished() ? heartbeat_state::kDone : heartbeat_state::kExecuting,
                          executor_->covered());
    if (executor_->finished() && !was_finished) protocol_.beatNow();  // peers waiting for it learn at once
  }
}

void Robot::stamp(Clock::time_point now) {
  if (!planning_started_ && protocol_.state() != ProtocolState::joining) planning_started_ = now;
  if (planning_ended_ || protocol_.state() != ProtocolState::planned) return;
  planning_ended_ = now;
  const auto& env = protocol_.replica();
  const int me = protocol_.myIndex();
  executor_.emplace(*mission_, mission_hash_, 0, my_id_, env.chosen(me), protocol_.digest());
  executor_->start(*transport_, now);
  protocol_.setActivity(executor_->finished() ? heartbeat_state::kDone : heartbeat_state::kExecuting,
                        executor_->covered());
}

RobotPhase Robot::phase() const {
  if (executor_) return executor_->finished() ? RobotPhase::finished : RobotPhase::executing;
  return protocol_.state() == ProtocolState::joining ? RobotPhase::joining : RobotPhase::planning;
}

bool Robot::fleetSettled(Clock::time_point now) const {
  const auto silent = std::chrono::milliseconds(mission_->timing.dead_after_ms);
  for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
    if (k == protocol_.myIndex()) continue;
    const auto& peer = protocol_.peer(k);
    const bool gone = peer.state == heartbeat_state::kDone || peer.state == heartbeat_state::kLeaving;
    if (!gone && !(peer.heard && now - peer.last_heard > silent)) return false;
  }
  return true;
}

}  // namespace dodge::agent
