#include "dodge/agent/replan_coordinator.hpp"

#include <algorithm>
#include <exception>

namespace dodge::agent {

LocalRobot::~LocalRobot() = default;

namespace {

std::string idList(const std::vector<std::uint32_t>& ids) {
  std::string s = "{";
  for (std::size_t k = 0; k < ids.size(); ++k) s += (k ? ", " : "") + std::to_string(ids[k]);
  return s + "}";
}

bool holds(const std::vector<std::uint32_t>& ids, std::uint32_t id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

}  // namespace

ReplanCoordinator::ReplanCoordinator(const config::Mission& mission, std::uint64_t mission_hash, int my_id,
                                     Transport& transport, FleetLedger& ledger, LocalRobot& local)
    : mission_(&mission),
      mission_hash_(mission_hash),
      my_id_(my_id),
      my_index_(config::robotIndex(mission, static_cast<std::uint32_t>(my_id))),
      transport_(&transport),
      ledger_(&ledger),
      local_(&local),
      last_progress_(mission.robots.size(), {0, 0}) {}

void ReplanCoordinator::log(const std::string& line) const {
  if (log_) log_("robot " + std::to_string(my_id_) + ": " + line);
}

bool ReplanCoordinator::isDead(int index) const { return std::binary_search(dead_.begin(), dead_.end(), index); }

std::vector<std::uint32_t> ReplanCoordinator::deadIds() const {
  std::vector<std::uint32_t> ids;
  for (const int d : dead_) ids.push_back(static_cast<std::uint32_t>(mission_->robots[static_cast<std::size_t>(d)].id));
  return ids;
}

std::vector<int> ReplanCoordinator::indicesOf(const std::vector<std::uint32_t>& ids) const {
  std::vector<int> indices;
  for (const auto id : ids) indices.push_back(config::robotIndex(*mission_, id));
  return indices;
}

std::uint32_t ReplanCoordinator::knownDriven(int index) const {
  const auto& last = last_progress_[static_cast<std::size_t>(index)];
  return last.first == ledger_->assignment(index).epoch ? last.second : 0;
}

bool ReplanCoordinator::routeDriven(int index) const {
  const auto& a = ledger_->assignment(index);
  return !a.route.waypoints.empty() && knownDriven(index) >= a.route.waypoints.size();
}

void ReplanCoordinator::onProgress(const Progress& message) {
  const int k = config::robotIndex(*mission_, message.robot_id);
  if (self_dead_ || k < 0 || message.mission_hash != mission_hash_) return;
  auto& last = last_progress_[static_cast<std::size_t>(k)];
  if (message.epoch > last.first || (message.epoch == last.first && message.mini_cells_covered > last.second)) {
    last = {message.epoch, message.mini_cells_covered};
  }
}

bool ReplanCoordinator::declareDead(const std::vector<int>& indices, Clock::time_point now, const char* why) {
  bool grew = false;
  for (const int k : indices) {
    if (k < 0 || isDead(k)) continue;
    if (k == my_index_) {
      self_dead_ = true;
      local_->stopForGood(now);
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

bool ReplanCoordinator::replanNeeded() const {
  const auto& ids = local_->problem().ids;
  for (const int d : dead_) {
    const bool in_epoch = std::find(ids.begin(), ids.end(), mission_->robots[static_cast<std::size_t>(d)].id) != ids.end();
    if (in_epoch && !local_->planned()) return true;  // it owes turns
    const auto& a = ledger_->assignment(d);
    if (!a.subarea.empty() && knownDriven(d) < a.route.waypoints.size()) return true;  // it left cells uncovered
  }
  return false;
}

void ReplanCoordinator::afterDetection(Clock::time_point now) {
  if (now < hold_off_until_) return;  // catching up after a stall, as onAck
  if (!self_dead_ && dead_ != acked_dead_ && (replanNeeded() || !acks_.empty())) sendAck(now);
  tryCommit(now);
}

void ReplanCoordinator::sendAck(Clock::time_point now) {
  acked_dead_ = dead_;
  stopped_ = true;
  local_->stopDriving(now);
  const LocalRobot::RouteCut cut = local_->routeCut();
  ReplanAck ack;
  ack.mission_hash = mission_hash_;
  ack.epoch = committed_epoch_ + 1;
  ack.robot_id = static_cast<std::uint32_t>(my_id_);
  ack.dead_ids = deadIds();
  ack.route_epoch = cut.epoch;
  ack.planning_complete = local_->planned() && local_->problem().epoch == committed_epoch_;
  ack.applied_turns = static_cast<std::uint32_t>(local_->appliedLog().size());
  ack.mini_cells_covered = cut.covered;
  log("stops for re-planning epoch " + std::to_string(ack.epoch) + ", dead " + idList(ack.dead_ids));
  transport_->publish(ack);
  acks_[ack.robot_id] = ack;
}

void ReplanCoordinator::onAck(const ReplanAck& message, Clock::time_point now) {
  const int k = config::robotIndex(*mission_, message.robot_id);
  if (self_dead_ || message.mission_hash != mission_hash_ || k < 0 || k == my_index_ || isDead(k)) return;
  if (message.epoch != committed_epoch_ + 1) return;  // an older epoch's, or one past a commit not yet here
  declareDead(indicesOf(message.dead_ids), now, "in a peer's dead set");
  if (self_dead_) return;
  const auto it = acks_.find(message.robot_id);
  if (it == acks_.end() || message.dead_ids.size() >= it->second.dead_ids.size()) acks_[message.robot_id] = message;
  if (now < hold_off_until_) return;  // catching up after a stall: it acts once the news are in
  if (dead_ != acked_dead_) sendAck(now);
  tryCommit(now);
}

void ReplanCoordinator::tryCommit(Clock::time_point now) {
  if (self_dead_ || !stopped_ || now < hold_off_until_) return;
  // The coordinator is the lowest robot not in D: the next one takes over once it holds it dead.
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
  const ReplanCommit commit = makeCommit(alive_acks);
  log("coordinates epoch " + std::to_string(commit.epoch) + ": " + (commit.execution ? "execution" : "planning") +
      " re-plan, participants " + idList(commit.participant_ids));
  transport_->publish(commit);
  onCommit(commit, now);
}

ReplanCommit ReplanCoordinator::makeCommit(const std::vector<const ReplanAck*>& alive_acks) const {
  ReplanCommit commit;
  commit.mission_hash = mission_hash_;
  commit.epoch = committed_epoch_ + 1;
  commit.coordinator_id = static_cast<std::uint32_t>(my_id_);
  commit.parent = chain_.back();
  commit.dead_ids = deadIds();
  commit.execution = std::all_of(alive_acks.begin(), alive_acks.end(), [](const ReplanAck* a) { return a->planning_complete; });
  if (commit.execution) {
    std::vector<int> participants;
    if (mission_->replan.participants == config::ReplanParticipants::neighbours) {
      std::vector<int> unfinished;
      for (const int d : dead_) {
        if (!ledger_->assignment(d).subarea.empty()) unfinished.push_back(d);
      }
      participants = ledger_->neighboursOf(unfinished);
    }
    if (participants.empty()) {
      for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
        if (!isDead(k)) participants.push_back(k);
      }
    }
    for (const int p : participants) {
      const auto& a = ledger_->assignment(p);
      if (a.route.waypoints.empty()) continue;
      const auto id = static_cast<std::uint32_t>(mission_->robots[static_cast<std::size_t>(p)].id);
      const ReplanAck& ack = acks_.at(id);
      commit.participant_ids.push_back(id);
      commit.cuts.push_back(ack.route_epoch == a.epoch ? std::max<std::uint32_t>(ack.mini_cells_covered, 1) : 1);
    }
  } else {
    std::uint32_t keep = UINT32_MAX;
    for (const ReplanAck* a : alive_acks) keep = std::min(keep, a->applied_turns);
    commit.keep_turns = keep;
    for (const int id : local_->problem().ids) {
      const int k = config::robotIndex(*mission_, static_cast<std::uint32_t>(id));
      if (!isDead(k)) commit.participant_ids.push_back(static_cast<std::uint32_t>(id));
    }
  }
  for (const int d : dead_) commit.dead_progress.push_back(knownDriven(d));
  return commit;
}

bool ReplanCoordinator::wellFormed(const ReplanCommit& commit) const {
  if (commit.mission_hash != mission_hash_ || config::robotIndex(*mission_, commit.coordinator_id) < 0) return false;
  const auto inMission = [&](std::uint32_t id) { return config::robotIndex(*mission_, id) >= 0; };
  if (!std::all_of(commit.dead_ids.begin(), commit.dead_ids.end(), inMission)) return false;
  if (!std::all_of(commit.participant_ids.begin(), commit.participant_ids.end(), inMission)) return false;
  if (commit.execution ? commit.cuts.size() != commit.participant_ids.size() : !commit.cuts.empty()) return false;
  return commit.dead_progress.size() == commit.dead_ids.size();
}

void ReplanCoordinator::hold(const ReplanCommit& commit) {
  for (const auto& h : held_commits_) {
    if (h == commit) return;
  }
  if (held_commits_.size() >= kMaxHeldCommits) {
    log("dropped a held commit for epoch " + std::to_string(commit.epoch) + " by robot " +
        std::to_string(commit.coordinator_id) + ": " + std::to_string(kMaxHeldCommits) + " held already");
    return;
  }
  held_commits_.push_back(commit);
}

void ReplanCoordinator::onCommit(const ReplanCommit& commit, Clock::time_point now) {
  if (self_dead_ || !wellFormed(commit) || commit.epoch == 0) return;
  const auto me = static_cast<std::uint32_t>(my_id_);
  if (!local_->planningBegan()) {
    // Only a restarted process hears commits before its fleet starts: its old self is being
    // declared dead, which it reads in the commit's dead set (or in a later commit).
    if (holds(commit.dead_ids, me)) declareDead({my_index_}, now, "in the fleet's commit");
    else hold(commit);
    return;
  }
  const std::uint64_t digest = commitDigest(commit);
  if (commit.epoch <= committed_epoch_ && chain_[commit.epoch] == digest) return;  // re-delivered
  if (commit.epoch > committed_epoch_ + 1 || commit.parent != chain_[commit.epoch - 1]) {
    // Ahead of this robot, or on a branch it does not follow: applied if its parent is applied.
    hold(commit);
    return;
  }
  if (commit.epoch == committed_epoch_ + 1) {
    applyInOrder(commit, now);
    return;
  }
  // A sibling of the commit this robot applied for that epoch: two coordinators that could not
  // hear each other (one falsely suspected, or a partition). The winner is kept everywhere.
  const ReplanCommit& mine = history_[commit.epoch];
  const std::string which = "epoch " + std::to_string(commit.epoch) + ": robot " + std::to_string(commit.coordinator_id) +
                            "'s commit (dead " + idList(commit.dead_ids) + ")";
  if (!commitWins(commit, mine)) {
    log(which + " loses to robot " + std::to_string(mine.coordinator_id) + "'s, which this robot follows");
    return;
  }
  if (holds(commit.dead_ids, me)) {
    log(which + " wins over robot " + std::to_string(mine.coordinator_id) + "'s and holds this robot dead");
    declareDead({my_index_}, now, "in the commit that won its epoch");
    return;
  }
  if (commit.epoch == committed_epoch_ && before_last_commit_) {
    switchTo(commit, now);
    return;
  }
  log(which + " wins, but this robot has applied epoch " + std::to_string(committed_epoch_) +
      " since: it keeps its own branch (its cells stay covered)");
}

void ReplanCoordinator::applyInOrder(const ReplanCommit& commit, Clock::time_point now) {
  applyCommit(commit, now);
  const auto next = [&] {
    return std::find_if(held_commits_.begin(), held_commits_.end(), [&](const ReplanCommit& h) {
      return h.epoch == committed_epoch_ + 1 && h.parent == chain_.back();
    });
  };
  for (auto it = next(); it != held_commits_.end() && !self_dead_; it = next()) {
    const ReplanCommit c = *it;
    held_commits_.erase(it);
    applyCommit(c, now);
  }
}

void ReplanCoordinator::switchTo(const ReplanCommit& commit, Clock::time_point now) {
  log("epoch " + std::to_string(commit.epoch) + ": switches to robot " + std::to_string(commit.coordinator_id) +
      "'s commit");
  // The winner applies to the state the loser was applied to: its ledger, its epoch and the
  // turns applied in it (the epoch started again has applied none).
  BeforeCommit before = std::move(*before_last_commit_);
  *ledger_ = before.ledger;
  local_->startEpoch(before.problem);
  committed_epoch_ = commit.epoch - 1;
  applyCommit(commit, now, std::move(before));
}

void ReplanCoordinator::applyCommit(const ReplanCommit& commit, Clock::time_point now, std::optional<BeforeCommit> before) {
  declareDead(indicesOf(commit.dead_ids), now, "in the fleet's commit");
  if (self_dead_) return;
  if (commit.execution && !local_->hasPlan()) {
    log("dropped a commit for epoch " + std::to_string(commit.epoch) + ": execution re-plan before any plan");
    return;
  }
  before_last_commit_ = before ? std::move(*before) : BeforeCommit{*ledger_, local_->problem(), local_->appliedLog()};
  EpochProblem next;
  try {
    next = ledger_->applyCommit(commit, before_last_commit_->problem, before_last_commit_->log);
  } catch (const std::exception& e) {
    // A commit that does not fit this robot's ledger never touches it.
    *ledger_ = before_last_commit_->ledger;
    log("dropped the commit for epoch " + std::to_string(commit.epoch) + " by robot " +
        std::to_string(commit.coordinator_id) + ": " + e.what());
    return;
  }
  committed_epoch_ = commit.epoch;
  chain_.resize(commit.epoch);
  chain_.push_back(commitDigest(commit));
  history_.resize(commit.epoch);
  history_.push_back(commit);
  acks_.clear();
  const bool taking_part = holds(commit.participant_ids, static_cast<std::uint32_t>(my_id_));
  log("epoch " + std::to_string(commit.epoch) + " committed by robot " + std::to_string(commit.coordinator_id) +
      ": dead " + idList(commit.dead_ids) + ", participants " + idList(commit.participant_ids) +
      (taking_part ? "" : "; this robot goes on with its route"));
  local_->startEpoch(std::move(next));
  stopped_ = false;
  if (!taking_part) local_->resumeDriving(now);
  // A death that came after this robot's ack starts the next epoch at once.
  if (dead_ != acked_dead_ && replanNeeded()) sendAck(now);
}

}  // namespace dodge::agent
