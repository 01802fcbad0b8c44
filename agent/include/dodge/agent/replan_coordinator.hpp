#pragma once
// The re-planning agreement of replan.hpp ("Agreement", steps 1 and 2, and "Conflicts") as a
// plain state machine: acks, commits, the coordinator and its hand-over, the dead set D and the
// rollback to a winning commit. Messages and time in, acks and commits out through a Transport;
// no DDS, no threads. What it needs of its own robot (the epoch being planned, where it stands
// on its route) and what it makes it do (stop, resume, plan an epoch) goes through LocalRobot,
// so that it can be driven alone in tests. Failure detection (failure_detector.hpp) tells it
// whom to declare dead; step 3 (what an epoch re-plans) is FleetLedger::applyCommit.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dodge/agent/messages.hpp"
#include "dodge/agent/replan.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/config/mission.hpp"

namespace dodge::agent {

using Clock = std::chrono::steady_clock;

// The coordinator's view of, and hold on, the robot it runs in (Robot implements it).
class LocalRobot {
 public:
  virtual ~LocalRobot();

  // The epoch being planned, or planned last (Protocol::problem), and whether its planning ended.
  virtual const EpochProblem& problem() const = 0;
  virtual bool planned() const = 0;
  // That epoch's turns applied so far (Protocol::appliedLog).
  virtual std::vector<std::pair<int, int>> appliedLog() const = 0;
  // Planning of epoch 0 has begun: every robot of the mission was heard.
  virtual bool planningBegan() const = 0;
  // Some epoch's plan is recorded in the ledger (an execution re-plan needs one).
  virtual bool hasPlan() const = 0;
  // The epoch of the route being driven and the mini-cells driven on it; (0, 0) without a route.
  struct RouteCut {
    std::uint32_t epoch = 0;
    std::uint32_t covered = 0;
  };
  virtual RouteCut routeCut() const = 0;

  // Stop driving (acked: waiting for the commit), go on driving (a commit it takes no part in),
  // and stop for good (the fleet holds this robot dead).
  virtual void stopDriving(Clock::time_point now) = 0;
  virtual void resumeDriving(Clock::time_point now) = 0;
  virtual void stopForGood(Clock::time_point now) = 0;
  // Plan `problem` with its participants (Protocol::startEpoch).
  virtual void startEpoch(EpochProblem problem) = 0;

 protected:
  LocalRobot() = default;
  LocalRobot(const LocalRobot&) = default;
  LocalRobot& operator=(const LocalRobot&) = default;
};

class ReplanCoordinator {
 public:
  // `mission`, `transport`, `ledger` and `local` must outlive the coordinator. `my_id` must be a
  // robot of `mission` (Protocol's constructor has checked it).
  ReplanCoordinator(const config::Mission& mission, std::uint64_t mission_hash, int my_id, Transport& transport,
                    FleetLedger& ledger, LocalRobot& local);

  // Messages. Progress is remembered for the dead robots' cuts; an ack merges its dead set
  // and may make this robot ack again or commit; a commit is checked, held when it is ahead,
  // applied (or switched to, when it beats the one applied for its epoch).
  void onProgress(const Progress& message);
  void onAck(const ReplanAck& message, Clock::time_point now);
  void onCommit(const ReplanCommit& commit, Clock::time_point now);

  // Failure detection's verdict: adds mission indices to D (this robot's own index: it stops
  // for good). True when D grew.
  bool declareDead(const std::vector<int>& indices, Clock::time_point now, const char* why);
  // After a round of detection: acks when D grew and cells are at stake (or a peer has started
  // an ack), and commits when this robot coordinates and every survivor acked D.
  void afterDetection(Clock::time_point now);
  // This robot was itself not running: it acts on acks only from `until`, once the news are in.
  void holdOff(Clock::time_point until) { hold_off_until_ = until; }

  // The fleet has declared this robot dead: it takes no cells and stops.
  bool selfDead() const { return self_dead_; }
  // Acked, waiting for the commit.
  bool stopped() const { return stopped_; }
  bool isDead(int index) const;
  // D, mission indices ascending, and when this robot declared each one dead.
  const std::vector<int>& dead() const { return dead_; }
  const std::map<int, Clock::time_point>& declaredAt() const { return declared_at_; }
  std::uint32_t committedEpoch() const { return committed_epoch_; }
  // The latest Progress heard of robot `index`: (epoch, mini-cells covered).
  std::pair<std::uint32_t, std::uint32_t> progress(int index) const { return last_progress_.at(static_cast<std::size_t>(index)); }
  // Whether robot `index` has driven its whole route as the ledger holds it.
  bool routeDriven(int index) const;

  void setLogSink(std::function<void(std::string_view)> sink) { log_ = std::move(sink); }

 private:
  std::vector<std::uint32_t> deadIds() const;
  std::vector<int> indicesOf(const std::vector<std::uint32_t>& ids) const;
  // The mini-cells of robot `index`'s ledger route known driven (0 when its progress is of another epoch).
  std::uint32_t knownDriven(int index) const;
  // Whether D holds a robot whose route, as this robot knows it, is not finished.
  bool replanNeeded() const;
  void sendAck(Clock::time_point now);
  void tryCommit(Clock::time_point now);
  ReplanCommit makeCommit(const std::vector<const ReplanAck*>& alive_acks) const;
  // A commit whose ids are all of the mission and whose lists have matching lengths.
  bool wellFormed(const ReplanCommit& commit) const;
  // Applies the commit that follows committed_epoch_, then the held ones that follow it.
  void applyInOrder(const ReplanCommit& commit, Clock::time_point now);
  void hold(const ReplanCommit& commit);
  struct BeforeCommit;
  // Applies `commit` to the current state, or to `before` (a switch of commits, rolled back).
  void applyCommit(const ReplanCommit& commit, Clock::time_point now, std::optional<BeforeCommit> before = std::nullopt);
  void switchTo(const ReplanCommit& commit, Clock::time_point now);
  void log(const std::string& line) const;

  const config::Mission* mission_;
  std::uint64_t mission_hash_;
  int my_id_;
  int my_index_;
  Transport* transport_;
  FleetLedger* ledger_;
  LocalRobot* local_;
  std::vector<int> dead_;  // D: mission indices, ascending
  std::map<int, Clock::time_point> declared_at_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> last_progress_;  // by mission index: (epoch, steps)
  std::uint32_t committed_epoch_ = 0;
  bool stopped_ = false;
  bool self_dead_ = false;
  std::vector<int> acked_dead_;                         // D of this robot's latest ack
  std::map<std::uint32_t, ReplanAck> acks_;             // by robot id: the latest ack for committed_epoch_ + 1
  // Commits not applied yet: later than committed_epoch_ + 1, on a branch this robot does not
  // follow, or heard before planning began. Bounded: a branch is a handful of epochs.
  static constexpr std::size_t kMaxHeldCommits = 256;
  std::vector<ReplanCommit> held_commits_;
  // The applied commits by epoch (history_[0] and chain_[0]: the mission's plan) and their
  // digests (chain_[0] = 0): a commit is applied when its parent is chain_'s last digest.
  std::vector<ReplanCommit> history_ = std::vector<ReplanCommit>(1);
  std::vector<std::uint64_t> chain_ = std::vector<std::uint64_t>(1, 0);
  // For a commit that loses to another for the same epoch: the state before it.
  struct BeforeCommit {
    FleetLedger ledger;
    EpochProblem problem;
    std::vector<std::pair<int, int>> log;
  };
  std::optional<BeforeCommit> before_last_commit_;
  Clock::time_point hold_off_until_{};
  std::function<void(std::string_view)> log_;
};

}  // namespace dodge::agent
