#pragma once
// Dead-peer detection (replan.hpp, "Detection"): a peer is dead when no heartbeat came for
// timing.dead_after_ms, when it announces that it leaves, or when it shows up with another
// incarnation after planning began. A robot that was itself not running (stopped, starved of
// CPU) cannot trust how long its peers have been silent: they get a fresh timeout. The verdicts
// go to the ReplanCoordinator, which keeps the dead set. No DDS, no threads.

#include <chrono>
#include <optional>
#include <vector>

#include "dodge/agent/protocol.hpp"
#include "dodge/agent/replan_coordinator.hpp"
#include "dodge/config/mission.hpp"

namespace dodge::agent {

class FailureDetector {
 public:
  // `mission` must outlive the detector; `my_index` is this robot's mission index.
  FailureDetector(const config::Mission& mission, int my_index) : mission_(&mission), my_index_(my_index) {}

  // Called at every tick. When the previous tick is more than two heartbeat periods ago, this
  // robot was not running: returns for how long. Its view of who is silent is stale then, so no
  // peer is judged silent before graceUntil() (a fresh timeout); a peer that announced that it
  // leaves is explicit news and is judged at once. catchUpUntil() (two heartbeat periods) is how
  // long the news that queued up during the stall take to be read.
  std::optional<std::chrono::milliseconds> noteTick(Clock::time_point now);
  Clock::time_point graceUntil() const { return grace_until_; }
  Clock::time_point catchUpUntil() const { return catch_up_until_; }
  bool judging(Clock::time_point now) const { return now >= grace_until_; }

  // Whether `message`, from the robot of mission index `index`, is a restarted process: a peer
  // heard before with another incarnation, once planning began.
  bool restarted(const Heartbeat& message, int index, const Protocol& protocol, std::uint64_t mission_hash) const;

  // The peers found dead at `now`, by mission index, from their heartbeats (`protocol`) and
  // what `coordinator` knows of their routes.
  struct Verdicts {
    std::vector<int> left_early;  // announced that they leave before the end of their routes
    std::vector<int> silent;      // no heartbeat for timing.dead_after_ms
    // The same after their progress (reliable) said their routes were driven: they left and their
    // leaving beats were lost (best effort), or stopped with nothing left to re-plan; not a
    // failure of the mission.
    std::vector<int> silent_done;
    std::vector<int> departed;    // left with their routes driven: no re-plan needed
  };
  Verdicts judge(const Protocol& protocol, const ReplanCoordinator& coordinator, Clock::time_point now) const;

 private:
  const config::Mission* mission_;
  int my_index_;
  std::optional<Clock::time_point> last_tick_;
  Clock::time_point grace_until_{};
  Clock::time_point catch_up_until_{};
};

}  // namespace dodge::agent
