#pragma once
// Records each epoch's plan in the fleet's ledger once its planning has ended on the replica:
// the replica's partition after the mission's post-passes (trimming double claims, balancing
// sizes: plan/balance.hpp), which are the same on every robot because the replicas are. The
// ledger builds every participant's route from it (replan.hpp), the executor drives this robot's.

#include <chrono>
#include <cstdint>
#include <optional>

#include "dodge/agent/protocol.hpp"
#include "dodge/agent/replan.hpp"
#include "dodge/config/mission.hpp"

namespace dodge::agent {

class PlanRecorder {
 public:
  // `mission` must outlive the recorder.
  explicit PlanRecorder(const config::Mission& mission) : mission_(&mission) {}

  // When `protocol` has finished planning an epoch whose plan is not recorded yet (an older
  // epoch planned again after a switch of commits is not): records it in `ledger`. Returns how
  // long that took (the post-passes and routes, synchronous on every replica) when it recorded.
  std::optional<std::chrono::milliseconds> recordIfPlanned(const Protocol& protocol, FleetLedger& ledger);
  // Some epoch's plan is recorded.
  bool recordedAny() const { return next_epoch_ > 0; }

 private:
  const config::Mission* mission_;
  std::uint32_t next_epoch_ = 0;  // epochs below it are recorded
};

}  // namespace dodge::agent
