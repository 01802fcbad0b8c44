#pragma once
// The daemon's planning protocol as a plain state machine: messages and time in, messages out
// through a Transport, no DDS and no threads. It runs Algorithm 1 of Liu, Hu, Dong,
// "Decentralized Coverage Path Planning with Reinforcement Learning and Dual Guidance" across
// the fleet: rounds, each robot once a round in the order the replica gives (policy::TurnOrder:
// id order, or the most hemmed-in robot first); robot i waits for the choices of the robots
// before it in the round, chooses on its replica with its ChoicePolicy, publishes the NodeChoice
// and applies it. Every robot applies every choice in the same order, buffering early ones keyed
// by (round, robot), so every replica is the same; a ReplicaDigest after each own choice lets
// peers and the monitor check.
//
// Lifecycle: joining (waiting to hear every robot of the mission with the same mission hash)
// -> planning (rounds) -> planned (full coverage on the replica). After a death the robot
// (robot.hpp) starts a re-planning epoch (replan.hpp) with startEpoch: the same rounds among that
// epoch's participants on that epoch's cells; a robot not taking part keeps its replica idle.
// Messages of a later epoch than the current one are held until it starts.
//
// A bad message is counted by reason, logged the first time its reason is seen, dropped, and
// never touches the replica (legality is checked with the environment's rules before a step).

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/agent/choice_policy.hpp"
#include "dodge/agent/messages.hpp"
#include "dodge/agent/reason_counter.hpp"
#include "dodge/agent/replan.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/policy/environment.hpp"

namespace dodge::agent {

using Clock = std::chrono::steady_clock;

enum class ProtocolState { joining, planning, planned };
std::string_view toString(ProtocolState state);

// Why a message was dropped.
enum class Rejection {
  unknown_robot,       // robot_id is not in the mission
  other_mission,       // mission_hash differs from ours
  other_epoch,         // an epoch this robot is not in (an older one, or too far ahead)
  cell_out_of_range,   // cell is neither CELL_LAZY nor a cell index of the grid
  illegal_cell,        // not one of the robot's candidates (nor lazy) when its turn came
  duplicate_round,     // the same choice for this round and robot was already taken in
  conflicting_choice,  // another cell for a round and robot already taken in, or one claiming
                       // to be this robot's own choice that it never made
  stale_round,         // round 0, a round after planning ended, or further ahead than any plan runs
};
inline constexpr int kRejectionKinds = 8;
std::string_view toString(Rejection reason);

// FNV-1a over every robot's chosen cells in order (start first), robots in index order, each
// list prefixed by its length: equal digests mean equal replicas of the partition.
std::uint64_t replicaDigest(const policy::CoverageEnv& env);

// The replica every robot of `mission` starts from: its grid (or blocks of it, config::blockSize),
// ids and starts, `config` in deployment mode (ends at full coverage).
policy::CoverageEnv missionReplica(const config::Mission& mission, policy::EnvConfig config);

// Makes the choice policy of robot `index` of a re-planning epoch's replica.
using ChooserFactory = std::function<std::unique_ptr<ChoicePolicy>(const policy::CoverageEnv& env, int index)>;

class Protocol {
 public:
  // `mission` and `transport` must outlive the protocol.
  // Throws dodge::InputError when `my_id` is not a robot of `mission`, dodge::PlanningError when
  // the chooser's configuration cannot hold the mission (e.g. ids beyond its C_l).
  Protocol(const config::Mission& mission, std::uint64_t mission_hash, int my_id, std::uint64_t incarnation,
           std::unique_ptr<ChoicePolicy> chooser, Transport& transport);

  // What arrived; each may publish (this robot's choice when its turn has come).
  void onHeartbeat(const Heartbeat& message, Clock::time_point now);
  void onChoice(const NodeChoice& message, Clock::time_point now);
  void onDigest(const ReplicaDigest& message, Clock::time_point now);
  // Publishes a heartbeat when one is due (every timing.heartbeat_period_ms, the first at the
  // first tick) and makes this robot's choice when it is its turn.
  void tick(Clock::time_point now);

  // What the next heartbeats say once planning has ended: the executor's state
  // (heartbeat_state::kExecuting, kDone) and mini-cells covered.
  void setActivity(std::uint8_t heartbeat_state, std::uint32_t mini_cells_covered);
  // Publishes a heartbeat at once (between the periodic ones), e.g. when the activity changed.
  void beatNow();
  // Publishes kLeavingBeats heartbeats with heartbeat_state::kLeaving at once (each with its own
  // sequence number): this robot stops (SIGTERM, end of mission) and peers need not wait for it.
  static constexpr int kLeavingBeats = 3;
  void leave(Clock::time_point now);

  // A peer as its heartbeats describe it (this robot's own entry: heard, its incarnation).
  struct Peer {
    bool heard = false;
    std::uint64_t incarnation = 0;
    Clock::time_point last_heard{};
    std::uint8_t state = heartbeat_state::kJoining;  // Heartbeat.state of its latest beat
  };
  // By robot index (mission order).
  const Peer& peer(int index) const { return peers_.at(static_cast<std::size_t>(index)); }
  // This robot's index in the current epoch's replica (-1 when it does not take part) and in
  // the mission.
  int myIndex() const { return my_index_; }
  int myMissionIndex() const { return my_mission_index_; }
  // Ids of the mission's robots not heard yet (while joining: whom the fleet waits for).
  std::vector<int> unheardRobots() const;

  // Starts planning epoch `problem.epoch` (re-planning, replan.hpp); the chooser of this robot
  // is made with `make_chooser` when it takes part.
  void startEpoch(EpochProblem problem, const ChooserFactory& make_chooser);
  std::uint32_t epoch() const { return epoch_; }
  const EpochProblem& problem() const { return problem_; }
  // Whether this robot takes part in the current epoch.
  bool participating() const { return my_index_ >= 0; }
  // The turns applied in the current epoch: (robot index of the epoch, cell or -1 for lazy).
  std::vector<std::pair<int, int>> appliedLog() const;

  ProtocolState state() const { return state_; }
  int myId() const { return my_id_; }
  const policy::CoverageEnv& replica() const { return *env_; }
  std::uint64_t digest() const { return replicaDigest(*env_); }
  // Choices applied so far (turns of Algorithm 1, lazy ones included).
  int appliedTurns() const { return static_cast<int>(applied_cells_.size()); }
  std::uint64_t rejected(Rejection reason) const { return rejected_[reason]; }
  std::uint64_t rejectedTotal() const { return rejected_.total(); }
  const ReasonCounter<Rejection, kRejectionKinds>& rejections() const { return rejected_; }
  // Peers' digests that differed from this replica's digest after the same turn.
  std::uint64_t digestMismatches() const { return digest_mismatches_; }

  // Where log lines go (each starts with "robot <id>: "); none by default.
  void setLogSink(std::function<void(std::string_view)> sink) { log_ = std::move(sink); }

 private:
  void publishBeat(std::uint8_t state);
  void resetEpoch();
  bool holdForLater(std::uint64_t mission_hash, std::uint32_t epoch) const;
  static constexpr std::uint32_t kEpochsAhead = 64;
  static constexpr std::size_t kMaxHeld = 200000;
  // The slot of a (round, robot index) pair: (round - 1) * robots + index. Choices and digests
  // are keyed by slot; under a turn order other than ids (policy::TurnOrder) a round's slots are
  // applied in the order the replica says, so slot and turn differ.
  long long slotOf(std::uint32_t round, int index) const;
  // The turn (index into applied_cells_) at which `slot` was applied, or -1.
  long long turnAtSlot(long long slot) const;
  // Common checks of a choice or digest; returns the robot index or -1 (counted) when dropped.
  int admit(std::uint64_t mission_hash, std::uint32_t epoch, std::uint32_t round, std::uint32_t robot_id,
            std::string_view what);
  void reject(Rejection reason, const std::string& detail);
  void log(const std::string& line) const;
  // Applies buffered choices and this robot's own, in turn order, as far as it can.
  void drain();
  bool legal(int robot, int node);
  void apply(int robot, int node);
  void checkDigest(long long turn, std::uint64_t digest, std::uint32_t robot_id);

  const config::Mission* mission_;
  std::uint64_t mission_hash_;
  int my_id_;
  int my_mission_index_ = -1;
  int my_index_ = -1;
  std::uint64_t incarnation_;
  policy::EnvConfig config_;
  std::unique_ptr<ChoicePolicy> chooser_;
  Transport* transport_;
  EpochProblem problem_;
  std::uint32_t epoch_ = 0;
  std::unique_ptr<policy::CoverageEnv> env_;
  std::vector<NodeChoice> future_choices_;
  std::vector<ReplicaDigest> future_digests_;
  ProtocolState state_ = ProtocolState::joining;
  std::vector<Peer> peers_;                         // by robot index
  std::map<long long, int> pending_choices_;        // slot -> node, not yet applied
  struct PendingDigest {
    std::uint64_t digest;
    std::uint32_t robot_id;
  };
  // Peers' digests of slots not yet applied, checked when the slot is; a re-delivered digest is
  // simply checked again (digests are checks, never state).
  std::multimap<long long, PendingDigest> pending_digests_;
  std::vector<int> applied_cells_;                  // node applied at each turn
  std::vector<int> applied_robots_;                 // robot index of each turn
  std::vector<std::uint64_t> digest_after_;         // replica digest after each turn
  std::vector<long long> turn_at_slot_;             // turn of each slot applied, -1 for one not yet
  long long max_turns_ = 0;                         // beyond this slot no plan runs (stale_round)
  ReasonCounter<Rejection, kRejectionKinds> rejected_;
  std::uint64_t digest_mismatches_ = 0;
  std::uint64_t heartbeat_sequence_ = 0;
  std::uint8_t activity_state_ = heartbeat_state::kPlanning;  // once planned
  std::uint32_t mini_cells_covered_ = 0;
  bool beat_sent_ = false;
  Clock::time_point next_beat_{};
  std::vector<int> candidates_;
  std::function<void(std::string_view)> log_;
};

}  // namespace dodge::agent
