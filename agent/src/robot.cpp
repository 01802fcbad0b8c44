#include "dodge/agent/robot.hpp"

#include <algorithm>
#include <string>
#include <type_traits>
#include <variant>

#include "dodge/plan/balance.hpp"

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

namespace {

std::string idList(const std::vector<std::uint32_t>& ids) {
  std::string s = "{";
  for (std::size_t k = 0; k < ids.size(); ++k) s += (k ? ", " : "") + std::to_string(ids[k]);
  return s + "}";
}

// Of two commits for one epoch, the one every robot keeps: the smaller dead set (more robots
// kept), then the lower coordinator (replan.hpp, "Conflicts").
bool wins(const ReplanCommit& a, const ReplanCommit& b) {
  if (a.dead_ids.size() != b.dead_ids.size()) return a.dead_ids.size() < b.dead_ids.size();
  if (a.coordinator_id != b.coordinator_id) return a.coordinator_id < b.coordinator_id;
  return false;
}

}  // namespace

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
      last_progress_(mission.robots.size(), {0, 0}) {}

void Robot::setLogSink(std::function<void(std::string_view)> sink) {
  log_ = sink;
  protocol_.setLogSink(std::move(sink));
}

void Robot::log(const std::string& line) const {
  if (log_) log_("robot " + std::to_string(my_id_) + ": " + line);
}

void Robot::receive(const Message& message, Clock::time_point now) {
  if (told_dead_) return;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, Heartbeat>) onHeartbeat(m, now);
        else if constexpr (std::is_same_v<M, NodeChoice>) protocol_.onChoice(m, now);
        else if constexpr (std::is_same_v<M, ReplicaDigest>) protocol_.onDigest(m, now);
        else if constexpr (std::is_same_v<M, Progress>) onProgress(m);
        else if constexpr (std::is_same_v<M, ReplanAck>) onAck(m, now);
        else if constexpr (std::is_same_v<M, ReplanCommit>) onCommit(m, now);
      },
      message);
  stamp(now);
}

void Robot::onHeartbeat(const Heartbeat& message, Clock::time_point now) {
  const int k = config::robotIndex(*mission_, message.robot_id);
  if (k >= 0 && isDead(k)) return;  // dead stays dead
  // A restarted process (another incarnation) after planning began has lost its state.
  if (k >= 0 && k != my_index_ && planning_started_ && message.mission_hash == mission_hash_ &&
      protocol_.peer(k).heard && message.incarnation != protocol_.peer(k).incarnation) {
    addDead({k}, now, "restarted (another incarnation)");
    return;
  }
  protocol_.onHeartbeat(message, now);
}

void Robot::onProgress(const Progress& message) {
  const int k = config::robotIndex(*mission_, message.robot_id);
  if (k < 0 || message.mission_hash != mission_hash_) return;
  auto& last = last_progress_[static_cast<std::size_t>(k)];
  if (message.epoch > last.first || (message.epoch == last.first && message.mini_cells_covered > last.second)) {
    last = {message.epoch, message.mini_cells_covered};
  }
}

bool Robot::isDead(int index) const { return std::binary_search(dead_.begin(), dead_.end(), index); }

std::vector<std::uint32_t> Robot::deadIds() const {
  std::vector<std::uint32_t> ids;
  for (const int d : dead_) ids.push_back(static_cast<std::uint32_t>(mission_->robots[static_cast<std::size_t>(d)].id));
  return ids;
}

bool Robot::addDead(const std::vector<int>& indices, Clock::time_point now, const char* why) {
  bool grew = false;
  for (const int k : indices) {
    if (k < 0 || isDead(k)) continue;
    if (k == my_index_) {
      told_dead_ = true;
      if (executor_) executor_->pause(now);
      log("the fleet has declared this robot dead (" + std::string(why) + "): it takes no cells and stops");
      return false;
    }
    dead_.insert(std::lower_bound(dead_.begin(), dead_.end(), k), k);
    declared_at_[k] = now;
    grew = true;
    log("robot " + std::to_string(mission_->robots[static_cast<std::size_t>(k)].id) + " is out of the fleet (" + why + ")");
  }
  return grew;
}

bool Robot::replanNeeded() const {
  for (const int d : dead_) {
    const auto& a = ledger_.assignment(d);
    const bool in_epoch = std::find(protocol_.problem().ids.begin(), protocol_.problem().ids.end(),
                                    mission_->robots[static_cast<std::size_t>(d)].id) != protocol_.problem().ids.end();
    if (in_epoch && protocol_.state() != ProtocolState::planned) return true;  // it owes turns
    const auto& last = last_progress_[static_cast<std::size_t>(d)];
    const std::uint32_t done = last.first == a.epoch ? last.second : 0;
    if (!a.subarea.empty() && done < a.route.size()) return true;  // it left cells uncovered
  }
  return false;
}

void Robot::sendAck(Clock::time_point now) {
  acked_dead_ = dead_;
  stopped_ = true;
  if (executor_) executor_->pause(now);
  ReplanAck ack;
  ack.mission_hash = mission_hash_;
  ack.epoch = committed_epoch_ + 1;
  ack.robot_id = static_cast<std::uint32_t>(my_id_);
  ack.dead_ids = deadIds();
  ack.route_epoch = executor_ ? executor_->plan().epoch : 0;
  ack.planning_complete = protocol_.state() == ProtocolState::planned && protocol_.epoch() == committed_epoch_;
  ack.applied_turns = static_cast<std::uint32_t>(protocol_.appliedTurns());
  ack.mini_cells_covered = executor_ ? executor_->covered() : 0;
  log("stops for re-planning epoch " + std::to_string(ack.epoch) + ", dead " + idList(ack.dead_ids));
  transport_->publish(ack);
  acks_[ack.robot_id] = ack;
}

void Robot::onAck(const ReplanAck& message, Clock::time_point now) {
  const int k = config::robotIndex(*mission_, message.robot_id);
  if (message.mission_hash != mission_hash_ || k < 0 || k == my_index_ || isDead(k)) return;
  if (message.epoch != committed_epoch_ + 1) return;  // an older epoch's, or one past a commit not yet here
  std::vector<int> dead;
  for (const auto id : message.dead_ids) dead.push_back(config::robotIndex(*mission_, id));
  addDead(dead, now, "in a peer's dead set");
  if (told_dead_) return;
  const auto it = acks_.find(message.robot_id);
  if (it == acks_.end() || message.dead_ids.size() >= it->second.dead_ids.size()) acks_[message.robot_id] = message;
  if (now < grace_until_) return;  // catching up after a stall: it acts once the news are in (tick)
  if (dead_ != acked_dead_) sendAck(now);
  tryCommit(now);
}

void Robot::tryCommit(Clock::time_point now) {
  if (told_dead_ || !stopped_ || now < grace_until_) return;
  int coordinator = -1;
  for (int k = 0; k < static_cast<int>(mission_->robots.size()) && coordinator < 0; ++k) {
    if (!isDead(k)) coordinator = k;
  }
  if (coordinator != my_index_) return;
  const std::vector<std::uint32_t> dead = deadIds();
  std::vector<const ReplanAck*> alive_acks;
  for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
    if (isDead(k)) continue;
    const auto it = acks_.find(static_cast<std::uint32_t>(mission_->robots[static_cast<std::size_t>(k)].id));
    if (it == acks_.end() || it->second.dead_ids != dead) return;  // not everyone has stopped for this dead set
    alive_acks.push_back(&it->second);
  }
  ReplanCommit commit;
  commit.mission_hash = mission_hash_;
  commit.epoch = committed_epoch_ + 1;
  commit.coordinator_id = static_cast<std::uint32_t>(my_id_);
  commit.dead_ids = dead;
  commit.execution = std::all_of(alive_acks.begin(), alive_acks.end(), [](const ReplanAck* a) { return a->planning_complete; });
  if (commit.execution) {
    std::vector<int> participants;
    if (mission_->replan.participants == config::ReplanParticipants::neighbours) {
      std::vector<int> unfinished;
      for (const int d : dead_) {
        if (!ledger_.assignment(d).subarea.empty()) unfinished.push_back(d);
      }
      participants = ledger_.neighboursOf(unfinished);
    }
    if (participants.empty()) {
      for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
        if (!isDead(k)) participants.push_back(k);
      }
    }
    for (const int p : participants) {
      const auto& a = ledger_.assignment(p);
      if (a.route.empty()) continue;
      const auto id = static_cast<std::uint32_t>(mission_->robots[static_cast<std::size_t>(p)].id);
      const ReplanAck& ack = acks_.at(id);
      commit.participant_ids.push_back(id);
      commit.cuts.push_back(ack.route_epoch == a.epoch ? std::max<std::uint32_t>(ack.mini_cells_covered, 1) : 1);
    }
  } else {
    std::uint32_t keep = UINT32_MAX;
    for (const ReplanAck* a : alive_acks) keep = std::min(keep, a->applied_turns);
    commit.keep_turns = keep;
    for (const int id : protocol_.problem().ids) {
      const int k = config::robotIndex(*mission_, static_cast<std::uint32_t>(id));
      if (!isDead(k)) commit.participant_ids.push_back(static_cast<std::uint32_t>(id));
    }
  }
  for (const int d : dead_) {
    const auto& last = last_progress_[static_cast<std::size_t>(d)];
    commit.dead_progress.push_back(last.first == ledger_.assignment(d).epoch ? last.second : 0);
  }
  log("coordinates epoch " + std::to_string(commit.epoch) + ": " + (commit.execution ? "execution" : "planning") +
      " re-plan, participants " + idList(commit.participant_ids));
  transport_->publish(commit);
  onCommit(commit, now);
}

void Robot::onCommit(const ReplanCommit& commit, Clock::time_point now) {
  if (commit.mission_hash != mission_hash_ || config::robotIndex(*mission_, commit.coordinator_id) < 0) return;
  for (const auto id : commit.dead_ids) {
    if (config::robotIndex(*mission_, id) < 0) return;
  }
  for (const auto id : commit.participant_ids) {
    if (config::robotIndex(*mission_, id) < 0) return;
  }
  if (commit.execution ? commit.cuts.size() != commit.participant_ids.size()
                       : !commit.cuts.empty()) return;
  if (commit.dead_progress.size() != commit.dead_ids.size()) return;
  if (std::find(commit.dead_ids.begin(), commit.dead_ids.end(), static_cast<std::uint32_t>(my_id_)) != commit.dead_ids.end()) {
    addDead({my_index_}, now, "in the fleet's commit");
    return;
  }
  if (!planning_started_) {
    // Only a restarted process hears commits before its fleet starts: its old self is being
    // declared dead, which it will read in a later commit.
    held_commits_[commit.epoch] = commit;
    return;
  }
  if (commit.epoch <= committed_epoch_) {
    // Another commit for the latest epoch (two coordinators): the winner is kept everywhere.
    if (commit.epoch == committed_epoch_ && committed_epoch_ > 0 && before_last_commit_ && wins(commit, last_commit_)) {
      log("epoch " + std::to_string(commit.epoch) + ": switches to robot " + std::to_string(commit.coordinator_id) +
          "'s commit");
      ledger_ = before_last_commit_->ledger;
      protocol_.startEpoch(before_last_commit_->problem, make_chooser_);
      committed_epoch_ = commit.epoch - 1;
      applyCommit(commit, now);
    }
    return;
  }
  if (commit.epoch > committed_epoch_ + 1) {
    held_commits_[commit.epoch] = commit;
    return;
  }
  applyCommit(commit, now);
  for (auto it = held_commits_.find(committed_epoch_ + 1); it != held_commits_.end() && !told_dead_;
       it = held_commits_.find(committed_epoch_ + 1)) {
    const ReplanCommit next = it->second;
    held_commits_.erase(it);
    applyCommit(next, now);
  }
}

void Robot::applyCommit(const ReplanCommit& commit, Clock::time_point now) {
  std::vector<int> dead;
  for (const auto id : commit.dead_ids) dead.push_back(config::robotIndex(*mission_, id));
  addDead(dead, now, "in the fleet's commit");
  if (told_dead_) return;
  if (commit.execution && !recorded_any_) {
    log("dropped a commit for epoch " + std::to_string(commit.epoch) + ": execution re-plan before any plan");
    return;
  }
  before_last_commit_ = BeforeCommit{ledger_, protocol_.problem(), protocol_.appliedLog()};
  EpochProblem next;
  try {
    next = ledger_.applyCommit(commit, protocol_.problem(), protocol_.appliedLog());
  } catch (const std::exception& e) {
    // A commit that does not fit this robot's ledger never touches it.
    ledger_ = before_last_commit_->ledger;
    log("dropped the commit for epoch " + std::to_string(commit.epoch) + " by robot " +
        std::to_string(commit.coordinator_id) + ": " + e.what());
    return;
  }
  committed_epoch_ = commit.epoch;
  last_commit_ = commit;
  acks_.clear();
  const bool taking_part =
      std::find(commit.participant_ids.begin(), commit.participant_ids.end(), static_cast<std::uint32_t>(my_id_)) !=
      commit.participant_ids.end();
  log("epoch " + std::to_string(commit.epoch) + " committed by robot " + std::to_string(commit.coordinator_id) +
      ": dead " + idList(commit.dead_ids) + ", participants " + idList(commit.participant_ids) +
      (taking_part ? "" : "; this robot goes on with its route"));
  protocol_.startEpoch(std::move(next), make_chooser_);
  stopped_ = false;
  if (!taking_part && executor_) executor_->resume(now);
  // A death that came after this robot's ack starts the next epoch at once.
  if (dead_ != acked_dead_ && replanNeeded()) sendAck(now);
}

void Robot::tick(Clock::time_point now) {
  if (told_dead_) return;
  // A robot that was itself not running (stopped, swapped out) cannot trust how long its peers
  // have been silent: they get a fresh timeout instead of being declared dead on stale news.
  const auto period = std::chrono::milliseconds(mission_->timing.heartbeat_period_ms);
  if (last_tick_ && now - *last_tick_ > 2 * period) {
    grace_until_ = now + std::chrono::milliseconds(mission_->timing.dead_after_ms);
    log("was not running for " + std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now - *last_tick_).count()) +
        " ms: peers get a fresh timeout");
  }
  last_tick_ = now;
  protocol_.tick(now);
  stamp(now);
  if (planning_started_ && now >= grace_until_) {    const auto silent = std::chrono::milliseconds(mission_->timing.dead_after_ms);
    std::vector<int> died_silent, died_left, departed;
    for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
      if (k == my_index_ || isDead(k)) continue;
      const auto& peer = protocol_.peer(k);
      const auto& a = ledger_.assignment(k);
      const auto& last = last_progress_[static_cast<std::size_t>(k)];
      const bool route_done = !a.route.empty() && last.first == a.epoch && last.second >= a.route.size();
      if (peer.state == heartbeat_state::kLeaving) (route_done ? departed : died_left).push_back(k);
      else if (peer.heard && now - peer.last_heard > silent) died_silent.push_back(k);
    }
    // A robot that leaves with its route driven needs no re-plan; it only leaves the fleet.
    addDead(died_left, now, "left before the end of its route");
    addDead(died_silent, now, "silent");
    addDead(departed, now, "left, its route driven");
    // Deaths found here or on a heartbeat (a restart) start an ack when cells are at stake or a
    // peer has started one.
    if (!told_dead_ && dead_ != acked_dead_ && (replanNeeded() || !acks_.empty())) sendAck(now);
    tryCommit(now);
  }
  if (executor_ && !told_dead_) {
    const bool was_finished = executor_->finished();
    executor_->tick(*transport_, now);
    protocol_.setActivity(stopped_                 ? heartbeat_state::kPlanning
                          : executor_->finished() ? heartbeat_state::kDone
                                                  : heartbeat_state::kExecuting,
                          executor_->covered());
    if (executor_->finished() && !was_finished) protocol_.beatNow();  // peers waiting for it learn at once
  }
}

void Robot::stamp(Clock::time_point now) {
  if (told_dead_) return;
  if (!planning_started_ && protocol_.state() != ProtocolState::joining) planning_started_ = now;
  if (protocol_.state() != ProtocolState::planned) return;
  if (recorded_any_ && protocol_.epoch() < recorded_epoch_) return;
  // This epoch's planning has ended on the replica: every robot records every participant's plan,
  // trimmed of double claims and balanced the same way on every robot (the replicas are equal).
  const EpochProblem& problem = protocol_.problem();
  const policy::CoverageEnv& replica = protocol_.replica();
  plan::Partition partition = replica.partition();
  plan::runPostPass(replica.grid(), problem.starts, partition,
                    plan::PostPass{!mission_->planning.keep_overlap, mission_->planning.balance});
  std::vector<std::vector<map::CellId>> subareas;
  for (auto& s : partition.subareas) subareas.push_back(std::move(s.cells));
  ledger_.recordPlan(problem, subareas);
  recorded_epoch_ = protocol_.epoch() + 1;
  recorded_any_ = true;
  if (protocol_.epoch() == 0) planning_ended_ = now;
  if (!protocol_.participating()) return;
  const int me = protocol_.myIndex();
  executor_.emplace(*mission_, mission_hash_, protocol_.epoch(), my_id_, subareas[static_cast<std::size_t>(me)],
                    problem.starts[static_cast<std::size_t>(me)], protocol_.digest());
  executor_->start(*transport_, now);
  protocol_.setActivity(executor_->finished() ? heartbeat_state::kDone : heartbeat_state::kExecuting, executor_->covered());
}

RobotPhase Robot::phase() const {
  if (told_dead_) return RobotPhase::dead;
  if (stopped_ || (committed_epoch_ > 0 && protocol_.participating() && protocol_.state() != ProtocolState::planned))
    return RobotPhase::replanning;
  if (executor_) return executor_->finished() ? RobotPhase::finished : RobotPhase::executing;
  return protocol_.state() == ProtocolState::joining ? RobotPhase::joining : RobotPhase::planning;
}

bool Robot::fleetSettled(Clock::time_point now) const {
  if (stopped_ || protocol_.state() != ProtocolState::planned) return false;
  const auto silent = std::chrono::milliseconds(mission_->timing.dead_after_ms);
  for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
    if (k == my_index_ || isDead(k)) continue;
    const auto& peer = protocol_.peer(k);
    const bool gone = peer.state == heartbeat_state::kDone || peer.state == heartbeat_state::kLeaving;
    if (!gone && !(peer.heard && now - peer.last_heard > silent)) return false;
  }
  return true;
}

}  // namespace dodge::agent
