#include "dodge/agent/robot.hpp"

#include <string>
#include <type_traits>
#include <variant>

namespace dodge::agent {

std::string_view toString(RobotPhase phase) {
  switch (phase) {
    case RobotPhase::joining: return "joining";
    case RobotPhase::planning: return "planning";
    case RobotPhase::executing: return "executing";
    case RobotPhase::finished: return "finished";
    case RobotPhase::replanning: return "replanning";
    case RobotPhase::dead: return "dead";
  }
  return "?";
}

std::string_view toString(RobotTransition transition) {
  switch (transition) {
    case RobotTransition::fleet_heard: return "fleet_heard";
    case RobotTransition::route_started: return "route_started";
    case RobotTransition::route_driven: return "route_driven";
    case RobotTransition::replan: return "replan";
    case RobotTransition::resumed: return "resumed";
    case RobotTransition::declared_dead: return "declared_dead";
  }
  return "?";
}

std::optional<RobotPhase> nextPhase(RobotPhase from, RobotTransition transition, bool has_route, bool route_done) {
  if (from == RobotPhase::dead) return std::nullopt;  // dead stays dead
  const bool planned_once = from != RobotPhase::joining;
  const RobotPhase driving = route_done ? RobotPhase::finished : RobotPhase::executing;
  switch (transition) {
    case RobotTransition::fleet_heard:
      if (from == RobotPhase::joining) return RobotPhase::planning;
      break;
    case RobotTransition::route_started:
      if (planned_once) return driving;
      break;
    case RobotTransition::route_driven:
      if (from == RobotPhase::executing && route_done) return RobotPhase::finished;
      break;
    case RobotTransition::replan: return RobotPhase::replanning;
    case RobotTransition::resumed:
      if (planned_once) return has_route ? driving : RobotPhase::planning;
      break;
    case RobotTransition::declared_dead: return RobotPhase::dead;
  }
  return std::nullopt;
}

Robot::Robot(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
             std::unique_ptr<ChoicePolicy> chooser, Transport& transport, ChooserFactory make_chooser)
    : mission_(&mission),
      mission_hash_(mission_hash),
      my_id_(my_id),
      my_index_(config::robotIndex(mission, static_cast<std::uint32_t>(my_id))),
      transport_(&transport),
      protocol_(mission, mission_hash, my_id, incarnation, std::move(chooser), transport),
      make_chooser_(make_chooser ? std::move(make_chooser)
                                 : ChooserFactory([config = protocol_.replica().config()](const policy::CoverageEnv&, int) {
                                     return std::make_unique<FirstCandidateChooser>(config);
                                   })),
      ledger_(mission),
      recorder_(mission),
      detector_(mission, my_index_),
      coordinator_(mission, mission_hash, my_id, transport, ledger_, *this) {}

void Robot::setLogSink(std::function<void(std::string_view)> sink) {
  log_ = sink;
  coordinator_.setLogSink(sink);
  protocol_.setLogSink(std::move(sink));
}

void Robot::log(const std::string& line) const {
  if (log_) log_("robot " + std::to_string(my_id_) + ": " + line);
}

void Robot::transition(RobotTransition t) {
  const bool has_route = executor_.has_value();
  if (const auto next = nextPhase(phase_, t, has_route, has_route && executor_->finished())) phase_ = *next;
}

void Robot::receive(const Message& message, Clock::time_point now) {
  if (coordinator_.selfDead() || std::holds_alternative<Plan>(message)) return;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, Heartbeat>) onHeartbeat(m, now);
        else if constexpr (std::is_same_v<M, NodeChoice>) protocol_.onChoice(m, now);
        else if constexpr (std::is_same_v<M, ReplicaDigest>) protocol_.onDigest(m, now);
        else if constexpr (std::is_same_v<M, Progress>) coordinator_.onProgress(m);
        else if constexpr (std::is_same_v<M, ReplanAck>) coordinator_.onAck(m, now);
        else if constexpr (std::is_same_v<M, ReplanCommit>) coordinator_.onCommit(m, now);
      },
      message);
  afterProtocolStep(now);
}

void Robot::onHeartbeat(const Heartbeat& message, Clock::time_point now) {
  const int k = config::robotIndex(*mission_, message.robot_id);
  if (k >= 0 && coordinator_.isDead(k)) return;  // dead stays dead
  if (planning_started_ && detector_.restarted(message, k, protocol_, mission_hash_)) {
    coordinator_.declareDead({k}, now, "restarted (another incarnation)");
    return;
  }
  protocol_.onHeartbeat(message, now);
}

void Robot::tick(Clock::time_point now) {
  if (coordinator_.selfDead()) return;
  if (const auto stalled = detector_.noteTick(now)) {
    coordinator_.holdOff(detector_.catchUpUntil());
    log("was not running for " + std::to_string(stalled->count()) + " ms: peers get a fresh timeout");
  }
  protocol_.tick(now);
  afterProtocolStep(now);
  if (planning_started_) detectDeaths(now);
  drive(now);
}

void Robot::detectDeaths(Clock::time_point now) {
  const FailureDetector::Verdicts v = detector_.judge(protocol_, coordinator_, now);
  // A robot that leaves with its route driven needs no re-plan; it only leaves the fleet.
  coordinator_.declareDead(v.left_early, now, "left before the end of its route");
  if (detector_.judging(now)) {
    coordinator_.declareDead(v.silent, now, "silent");
    coordinator_.declareDead(v.silent_done, now, "silent after its route was driven: left, its leaving unheard");
  }
  coordinator_.declareDead(v.departed, now, "left, its route driven");
  coordinator_.afterDetection(now);
}

void Robot::drive(Clock::time_point now) {
  if (!executor_ || coordinator_.selfDead()) return;
  const bool was_finished = executor_->finished();
  executor_->tick(*transport_, now);
  protocol_.setActivity(coordinator_.stopped()    ? heartbeat_state::kPlanning
                        : executor_->finished() ? heartbeat_state::kDone
                                                : heartbeat_state::kExecuting,
                        executor_->covered());
  if (executor_->finished() && !was_finished) protocol_.beatNow();  // peers waiting for it learn at once
  transition(RobotTransition::route_driven);
}

void Robot::afterProtocolStep(Clock::time_point now) {
  if (coordinator_.selfDead()) return;
  if (!planning_started_ && protocol_.state() != ProtocolState::joining) {
    planning_started_ = now;
    transition(RobotTransition::fleet_heard);
  }
  const auto recorded = recorder_.recordIfPlanned(protocol_, ledger_);
  if (!recorded) return;
  // A long one shows as "was not running"; the beacon keeps this robot heard meanwhile.
  log("epoch " + std::to_string(protocol_.epoch()) + ": post-passes and routes in " + std::to_string(recorded->count()) + " ms");
  if (protocol_.epoch() == 0) planning_ended_ = now;
  if (!protocol_.participating()) return;
  const FleetLedger::Assignment& mine = ledger_.assignment(my_index_);
  executor_.emplace(*mission_, mission_hash_, protocol_.epoch(), my_id_, mine.subarea, mine.route, protocol_.digest());
  executor_->start(*transport_, now);
  protocol_.setActivity(executor_->finished() ? heartbeat_state::kDone : heartbeat_state::kExecuting, executor_->covered());
  // A robot that acked a death meanwhile stays stopped for the commit.
  if (!coordinator_.stopped()) transition(RobotTransition::route_started);
}

LocalRobot::RouteCut Robot::routeCut() const {
  if (!executor_) return {};
  return {executor_->plan().epoch, executor_->covered()};
}

void Robot::stopDriving(Clock::time_point now) {
  if (executor_) executor_->pause(now);
  transition(RobotTransition::replan);
}

void Robot::resumeDriving(Clock::time_point now) {
  if (executor_) executor_->resume(now);
  transition(RobotTransition::resumed);
}

void Robot::stopForGood(Clock::time_point now) {
  if (executor_) executor_->pause(now);
  transition(RobotTransition::declared_dead);
}

void Robot::startEpoch(EpochProblem problem) {
  protocol_.startEpoch(std::move(problem), make_chooser_);
  if (protocol_.participating()) transition(RobotTransition::replan);
}

bool Robot::fleetSettled(Clock::time_point now) const {
  if (coordinator_.stopped() || protocol_.state() != ProtocolState::planned) return false;
  const auto silent = std::chrono::milliseconds(mission_->timing.dead_after_ms);
  for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
    if (k == my_index_ || coordinator_.isDead(k)) continue;
    const auto& peer = protocol_.peer(k);
    const bool gone = peer.state == heartbeat_state::kDone || peer.state == heartbeat_state::kLeaving;
    if (!gone && !(peer.heard && now - peer.last_heard > silent)) return false;
  }
  return true;
}

}  // namespace dodge::agent
