#include "dodge/agent/plan_recorder.hpp"

#include <chrono>
#include <optional>
#include <utility>
#include <vector>


namespace dodge::agent {

std::optional<std::chrono::milliseconds> PlanRecorder::recordIfPlanned(const Protocol& protocol, FleetLedger& ledger) {
  if (protocol.state() != ProtocolState::planned) return std::nullopt;
  if (protocol.epoch() < next_epoch_) return std::nullopt;
  const auto began = std::chrono::steady_clock::now();
  plan::Partition partition = epochPartition(protocol.problem(), protocol.replica(), mission_->planning.post_pass);
  std::vector<std::vector<map::CellId>> subareas;
  for (auto& s : partition.subareas) subareas.push_back(std::move(s.cells));
  ledger.recordPlan(protocol.problem(), subareas);
  next_epoch_ = protocol.epoch() + 1;
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - began);
}

}  // namespace dodge::agent
