#include "dodge/agent/plan_recorder.hpp"

#include <utility>
#include <vector>


namespace dodge::agent {

bool PlanRecorder::recordIfPlanned(const Protocol& protocol, FleetLedger& ledger) {
  if (protocol.state() != ProtocolState::planned) return false;
  if (protocol.epoch() < next_epoch_) return false;
  plan::Partition partition = epochPartition(protocol.problem(), protocol.replica(), mission_->planning.post_pass);
  std::vector<std::vector<map::CellId>> subareas;
  for (auto& s : partition.subareas) subareas.push_back(std::move(s.cells));
  ledger.recordPlan(protocol.problem(), subareas);
  next_epoch_ = protocol.epoch() + 1;
  return true;
}

}  // namespace dodge::agent
