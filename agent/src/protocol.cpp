#include "dodge/agent/protocol.hpp"

#include <algorithm>
#include <stdexcept>

#include "dodge/core/error.hpp"
#include "dodge/core/hash.hpp"
#include "dodge/agent/replan.hpp"

namespace dodge::agent {

std::string_view toString(ProtocolState state) {
  switch (state) {
    case ProtocolState::joining: return "joining";
    case ProtocolState::planning: return "planning";
    case ProtocolState::planned: return "planned";
  }
  return "?";
}

std::string_view toString(Rejection reason) {
  switch (reason) {
    case Rejection::unknown_robot: return "unknown robot";
    case Rejection::other_mission: return "other mission";
    case Rejection::other_epoch: return "other epoch";
    case Rejection::cell_out_of_range: return "cell out of range";
    case Rejection::illegal_cell: return "illegal cell";
    case Rejection::duplicate_round: return "duplicate round";
    case Rejection::conflicting_choice: return "conflicting choice";
    case Rejection::stale_round: return "stale round";
  }
  return "?";
}

std::uint64_t replicaDigest(const policy::CoverageEnv& env) {
  Fnv1a h;
  h.u64(static_cast<std::uint64_t>(env.robots()));
  for (int r = 0; r < env.robots(); ++r) {
    const auto& cells = env.chosen(r);
    h.u64(cells.size());
    for (const int c : cells) h.i64(c);
  }
  return h.value();
}

policy::CoverageEnv missionReplica(const config::Mission& mission, policy::EnvConfig config) {
  return epochReplica(missionProblem(mission), config);
}

namespace {

const config::Mission& checkedMission(const config::Mission& mission, int my_id) {
  if (config::robotIndex(mission, my_id) < 0) {
    throw InputError(mission.source + ": robots: no robot with id " + std::to_string(my_id) +
                     "\nhint: this robot's id must be one of the mission's robot ids");
  }
  return mission;
}

}  // namespace

Protocol::Protocol(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
                   std::unique_ptr<ChoicePolicy> chooser, Transport& transport)
    : mission_(&checkedMission(mission, my_id)),
      mission_hash_(mission_hash),
      my_id_(my_id),
      my_mission_index_(config::robotIndex(mission, my_id)),
      incarnation_(incarnation),
      config_(chooser->envConfig()),
      chooser_(std::move(chooser)),
      transport_(&transport),
      peers_(mission.robots.size()) {
  peers_[static_cast<std::size_t>(my_mission_index_)].heard = true;
  peers_[static_cast<std::size_t>(my_mission_index_)].incarnation = incarnation_;
  problem_ = missionProblem(mission);
  resetEpoch();
}

void Protocol::resetEpoch() {
  env_ = std::make_unique<policy::CoverageEnv>(epochReplica(problem_, config_));
  for (std::size_t k = 0; k < problem_.claims.size(); ++k) {
    for (const map::CellId c : problem_.claims[k]) env_->claim(static_cast<int>(k), c);
  }
  my_index_ = -1;
  for (std::size_t k = 0; k < problem_.ids.size(); ++k) {
    if (problem_.ids[k] == my_id_) my_index_ = static_cast<int>(k);
  }
  applied_cells_.clear();
  applied_robots_.clear();
  digest_after_.clear();
  turn_at_slot_.clear();
  pending_choices_.clear();
  pending_digests_.clear();
  const long long m = env_->robots();
  // Each run of m + 1 turns expands at least once (forced expansion), and a robot expands at
  // most once per cell: no plan needs more rounds than this.
  max_turns_ = ((m + 1) * env_->cells() + 1) * m;
}

void Protocol::startEpoch(EpochProblem problem, const ChooserFactory& make_chooser) {
  problem_ = std::move(problem);
  epoch_ = problem_.epoch;
  resetEpoch();
  chooser_.reset();
  if (my_index_ >= 0) {
    chooser_ = make_chooser(*env_, my_index_);
    for (const map::CellId c : problem_.claims[static_cast<std::size_t>(my_index_)]) chooser_->observe(*env_, my_index_, c);
  }
  state_ = ProtocolState::planning;
  log("epoch " + std::to_string(epoch_) + ": " + std::to_string(problem_.ids.size()) + " robots re-plan " +
      std::to_string(problem_.grid->freeCount()) + " cells" + (problem_.block > 1 ? " on " + std::to_string(problem_.block) + "x" + std::to_string(problem_.block) + " blocks" : std::string()) + (my_index_ >= 0 ? "" : "; this robot is not one of them"));
  // Choices and digests of this epoch that came early.
  std::vector<NodeChoice> choices;
  std::vector<ReplicaDigest> digests;
  for (auto it = future_choices_.begin(); it != future_choices_.end();) {
    if (it->epoch == epoch_) choices.push_back(*it);
    it = it->epoch <= epoch_ ? future_choices_.erase(it) : std::next(it);
  }
  for (auto it = future_digests_.begin(); it != future_digests_.end();) {
    if (it->epoch == epoch_) digests.push_back(*it);
    it = it->epoch <= epoch_ ? future_digests_.erase(it) : std::next(it);
  }
  for (const auto& c : choices) onChoice(c, Clock::time_point{});
  for (const auto& d : digests) onDigest(d, Clock::time_point{});
  drain();
}

std::vector<std::pair<int, int>> Protocol::appliedLog() const {
  std::vector<std::pair<int, int>> log;
  for (std::size_t t = 0; t < applied_cells_.size(); ++t) {
    const int node = applied_cells_[t];
    log.emplace_back(applied_robots_[t], node == env_->lazyNode() ? -1 : node);
  }
  return log;
}

void Protocol::log(const std::string& line) const {
  if (log_) log_("robot " + std::to_string(my_id_) + ": " + line);
}

void Protocol::reject(Rejection reason, const std::string& detail) {
  if (rejected_.count(reason)) log("dropped (" + std::string(toString(reason)) + "): " + detail);
}

long long Protocol::slotOf(std::uint32_t round, int index) const {
  return (static_cast<long long>(round) - 1) * env_->robots() + index;
}

long long Protocol::turnAtSlot(long long slot) const {
  return slot < static_cast<long long>(turn_at_slot_.size()) ? turn_at_slot_[static_cast<std::size_t>(slot)] : -1;
}

int Protocol::admit(std::uint64_t mission_hash, std::uint32_t epoch, std::uint32_t round, std::uint32_t robot_id,
                    std::string_view what) {
  // Messages are only spelled out when dropped: accepting one builds no strings.
  const auto from = [&] {
    return std::string(what) + " from robot " + std::to_string(robot_id) + " round " + std::to_string(round);
  };
  if (mission_hash != mission_hash_) {
    reject(Rejection::other_mission, from() + ": mission hash " + std::to_string(mission_hash) + ", expected " +
                                         std::to_string(mission_hash_));
    return -1;
  }
  if (config::robotIndex(*mission_, robot_id) < 0) {
    reject(Rejection::unknown_robot, from() + ": not a robot of " + mission_->source);
    return -1;
  }
  if (epoch != epoch_) {
    reject(Rejection::other_epoch, from() + ": epoch " + std::to_string(epoch) + ", this robot is in epoch " +
                                       std::to_string(epoch_));
    return -1;
  }
  int index = -1;
  for (std::size_t k = 0; k < problem_.ids.size(); ++k) {
    if (problem_.ids[k] == static_cast<int>(robot_id)) index = static_cast<int>(k);
  }
  if (index < 0) {
    reject(Rejection::unknown_robot, from() + ": not a robot of epoch " + std::to_string(epoch_));
    return -1;
  }
  if (round == 0 || slotOf(round, index) >= max_turns_) {
    reject(Rejection::stale_round, from() + ": round out of 1.." + std::to_string(max_turns_ / env_->robots()));
    return -1;
  }
  return index;
}

void Protocol::onHeartbeat(const Heartbeat& message, Clock::time_point now) {
  const auto from = [&] { return "heartbeat from robot " + std::to_string(message.robot_id); };
  if (message.mission_hash != mission_hash_) {
    reject(Rejection::other_mission, from() + ": mission hash " + std::to_string(message.mission_hash) +
                                         ", expected " + std::to_string(mission_hash_) + "; not joining it");
    return;
  }
  const int index = config::robotIndex(*mission_, message.robot_id);
  if (index < 0) {
    reject(Rejection::unknown_robot, from() + ": not a robot of " + mission_->source);
    return;
  }
  // Liveness and incarnations are recorded for the dead-peer layer; a changed incarnation (a
  // restart) is where it will take over.
  Peer& peer = peers_[static_cast<std::size_t>(index)];
  if (index != my_mission_index_) {
    peer.heard = true;
    peer.incarnation = message.incarnation;
    peer.last_heard = now;
    peer.state = message.state;
  }
  drain();
}

bool Protocol::holdForLater(std::uint64_t mission_hash, std::uint32_t epoch) const {
  // A later epoch's messages may come before its commit (other topics): kept, a bounded number.
  return mission_hash == mission_hash_ && epoch > epoch_ && epoch <= epoch_ + kEpochsAhead &&
         future_choices_.size() + future_digests_.size() < kMaxHeld;
}

void Protocol::onChoice(const NodeChoice& message, Clock::time_point /*now*/) {
  if (holdForLater(message.mission_hash, message.epoch)) {
    future_choices_.push_back(message);
    return;
  }
  const int index = admit(message.mission_hash, message.epoch, message.round, message.robot_id, "choice");
  if (index < 0) return;
  const auto from = [&] {
    return "choice from robot " + std::to_string(message.robot_id) + " round " + std::to_string(message.round);
  };
  if (message.cell < kCellLazy || message.cell >= env_->cells()) {
    reject(Rejection::cell_out_of_range, from() + ": cell " + std::to_string(message.cell) + ", expected -1 (lazy) or 0.." +
                                             std::to_string(env_->cells() - 1));
    return;
  }
  const int node = message.cell == kCellLazy ? env_->lazyNode() : message.cell;
  const long long slot = slotOf(message.round, index);
  const long long applied = turnAtSlot(slot);
  const auto pending = pending_choices_.find(slot);
  const int known = applied >= 0 ? applied_cells_[static_cast<std::size_t>(applied)]
                    : pending != pending_choices_.end() ? pending->second
                                                        : -2;
  if (known != -2) {
    if (known == node) {
      reject(Rejection::duplicate_round, from() + ": already taken in");
    } else {
      reject(Rejection::conflicting_choice, from() + ": cell " + std::to_string(message.cell) + ", but node " +
                                                std::to_string(known) + " was taken in for that turn");
    }
    return;
  }
  if (index == my_index_) {
    reject(Rejection::conflicting_choice, from() + ": claims this robot's own choice, which it has not made");
    return;
  }
  if (env_->done()) {
    reject(Rejection::stale_round, from() + ": planning ended at round " + std::to_string(env_->round()));
    return;
  }
  pending_choices_.emplace(slot, node);
  drain();
}

void Protocol::onDigest(const ReplicaDigest& message, Clock::time_point /*now*/) {
  if (holdForLater(message.mission_hash, message.epoch)) {
    future_digests_.push_back(message);
    return;
  }
  const int index = admit(message.mission_hash, message.epoch, message.round, message.robot_id, "digest");
  if (index < 0) return;
  const long long slot = slotOf(message.round, index);
  if (const long long turn = turnAtSlot(slot); turn >= 0) {
    checkDigest(turn, message.digest, message.robot_id);
  } else {
    pending_digests_.emplace(slot, PendingDigest{message.digest, message.robot_id});
  }
}

void Protocol::checkDigest(long long turn, std::uint64_t digest, std::uint32_t robot_id) {
  if (digest_after_[static_cast<std::size_t>(turn)] == digest) return;
  if (digest_mismatches_++ == 0) {
    log("replica diverges from robot " + std::to_string(robot_id) + "'s after turn " + std::to_string(turn) +
        ": digest " + std::to_string(digest) + ", ours " + std::to_string(digest_after_[static_cast<std::size_t>(turn)]));
  }
}

void Protocol::setActivity(std::uint8_t heartbeat_state, std::uint32_t mini_cells_covered) {
  activity_state_ = heartbeat_state;
  mini_cells_covered_ = mini_cells_covered;
}

void Protocol::leave(Clock::time_point /*now*/) {
  // Heartbeats are best effort: one lost leaving beat would leave peers waiting out the dead-peer
  // timeout (seen once under load), so it goes out a few times.
  for (int k = 0; k < kLeavingBeats; ++k) publishBeat(heartbeat_state::kLeaving);
}

void Protocol::beatNow() {
  // A robot that does not take part in the epoch being planned goes on driving: it says so.
  publishBeat(state_ == ProtocolState::joining                        ? heartbeat_state::kJoining
              : state_ == ProtocolState::planning && participating() ? heartbeat_state::kPlanning
                                                                      : activity_state_);
}

std::vector<int> Protocol::unheardRobots() const {
  std::vector<int> ids;
  for (std::size_t k = 0; k < peers_.size(); ++k) {
    if (!peers_[k].heard) ids.push_back(mission_->robots[k].id);
  }
  return ids;
}

void Protocol::publishBeat(std::uint8_t state) {
  Heartbeat beat;
  beat.robot_id = static_cast<std::uint32_t>(my_id_);
  beat.incarnation = incarnation_;
  beat.sequence_number = heartbeat_sequence_++;
  beat.state = state;
  beat.mission_hash = mission_hash_;
  beat.epoch = epoch_;
  beat.mini_cells_covered = mini_cells_covered_;
  transport_->publish(beat);
}

void Protocol::tick(Clock::time_point now) {
  if (!beat_sent_ || now >= next_beat_) {
    beatNow();
    next_beat_ = (beat_sent_ ? next_beat_ : now) + std::chrono::milliseconds(mission_->timing.heartbeat_period_ms);
    if (next_beat_ <= now) next_beat_ = now + std::chrono::milliseconds(mission_->timing.heartbeat_period_ms);
    beat_sent_ = true;
  }
  drain();
}

bool Protocol::legal(int robot, int node) {
  if (node == env_->lazyNode()) return true;
  env_->candidates(robot, candidates_);
  return std::binary_search(candidates_.begin(), candidates_.end(), node);
}

void Protocol::apply(int robot, int node) {
  const long long slot = slotOf(static_cast<std::uint32_t>(env_->round()), robot);
  env_->step(node);
  if (chooser_) chooser_->observe(*env_, robot, node);
  applied_cells_.push_back(node);
  applied_robots_.push_back(robot);
  digest_after_.push_back(replicaDigest(*env_));
  const long long turn = static_cast<long long>(digest_after_.size()) - 1;
  if (static_cast<long long>(turn_at_slot_.size()) <= slot) turn_at_slot_.resize(static_cast<std::size_t>(slot) + 1, -1);
  turn_at_slot_[static_cast<std::size_t>(slot)] = turn;
  const auto [first, last] = pending_digests_.equal_range(slot);
  for (auto it = first; it != last; ++it) checkDigest(turn, it->second.digest, it->second.robot_id);
  pending_digests_.erase(first, last);
}

void Protocol::drain() {
  if (state_ == ProtocolState::joining) {
    if (!std::all_of(peers_.begin(), peers_.end(), [](const Peer& p) { return p.heard; })) return;
    if (!transport_->readyToPlan()) return;
    state_ = ProtocolState::planning;
    log("every robot of " + mission_->source + " heard: planning");
  }
  // Turns in the replica's order (round by round); a dead robot's turns will be skipped here by
  // the dead-peer layer.
  while (state_ == ProtocolState::planning && !env_->done()) {
    const int robot = env_->currentRobot();
    const long long slot = slotOf(static_cast<std::uint32_t>(env_->round()), robot);
    const std::uint32_t round = static_cast<std::uint32_t>(env_->round());
    if (robot == my_index_ && my_index_ >= 0) {
      const int node = chooser_->choose(*env_, robot);
      if (!legal(robot, node)) {
        throw std::logic_error("robot " + std::to_string(my_id_) + ": the choice policy chose node " +
                               std::to_string(node) + ", not a candidate");
      }
      NodeChoice choice;
      choice.mission_hash = mission_hash_;
      choice.epoch = epoch_;
      choice.round = round;
      choice.robot_id = static_cast<std::uint32_t>(my_id_);
      choice.cell = node == env_->lazyNode() ? kCellLazy : node;
      transport_->publish(choice);
      apply(robot, node);
      ReplicaDigest digest;
      digest.mission_hash = mission_hash_;
      digest.epoch = epoch_;
      digest.round = round;
      digest.robot_id = choice.robot_id;
      digest.digest = digest_after_.back();
      transport_->publish(digest);
      continue;
    }
    const auto it = pending_choices_.find(slot);
    if (it == pending_choices_.end()) break;  // waiting for that robot's choice
    const int node = it->second;
    pending_choices_.erase(it);
    if (!legal(robot, node)) {
      reject(Rejection::illegal_cell, "choice from robot " + std::to_string(env_->id(robot)) + " round " +
                                          std::to_string(round) + ": node " + std::to_string(node) +
                                          " is not one of its candidates");
      break;  // a later, legal choice for this turn may still come
    }
    apply(robot, node);
  }
  if (state_ == ProtocolState::planning && env_->done()) {
    state_ = ProtocolState::planned;
    pending_choices_.clear();
    log("planned epoch " + std::to_string(epoch_) + ": full coverage after round " + std::to_string(env_->round()));
  }
}

}  // namespace dodge::agent
