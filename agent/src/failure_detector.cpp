#include "dodge/agent/failure_detector.hpp"

namespace dodge::agent {

std::optional<std::chrono::milliseconds> FailureDetector::noteTick(Clock::time_point now) {
  std::optional<std::chrono::milliseconds> stalled;
  const auto period = std::chrono::milliseconds(mission_->timing.heartbeat_period_ms);
  if (last_tick_ && now - *last_tick_ > 2 * period) {
    grace_until_ = now + std::chrono::milliseconds(mission_->timing.dead_after_ms);
    catch_up_until_ = now + 2 * period;
    stalled = std::chrono::duration_cast<std::chrono::milliseconds>(now - *last_tick_);
  }
  last_tick_ = now;
  return stalled;
}

bool FailureDetector::restarted(const Heartbeat& message, int index, const Protocol& protocol,
                                std::uint64_t mission_hash) const {
  return index >= 0 && index != my_index_ && message.mission_hash == mission_hash && protocol.peer(index).heard &&
         message.incarnation != protocol.peer(index).incarnation;
}

FailureDetector::Verdicts FailureDetector::judge(const Protocol& protocol, const ReplanCoordinator& coordinator,
                                                 Clock::time_point now) const {
  const auto silent = std::chrono::milliseconds(mission_->timing.dead_after_ms);
  Verdicts v;
  for (int k = 0; k < static_cast<int>(mission_->robots.size()); ++k) {
    if (k == my_index_ || coordinator.isDead(k)) continue;
    const auto& peer = protocol.peer(k);
    if (peer.state == heartbeat_state::kLeaving) (coordinator.routeDriven(k) ? v.departed : v.left_early).push_back(k);
    else if (peer.heard && now - peer.last_heard > silent) {
      (coordinator.routeDriven(k) ? v.silent_done : v.silent).push_back(k);
    }
  }
  return v;
}

}  // namespace dodge::agent
