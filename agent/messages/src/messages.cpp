#include "dodge/agent/messages.hpp"

#include "dodge/core/hash.hpp"

namespace dodge::agent {

std::uint64_t commitDigest(const ReplanCommit& commit) {
  Fnv1a h;
  const auto list = [&h](const std::vector<std::uint32_t>& values) {
    h.u64(values.size());
    for (const auto v : values) h.u64(v);
  };
  h.u64(commit.mission_hash);
  h.u64(commit.epoch);
  h.u64(commit.coordinator_id);
  list(commit.dead_ids);
  list(commit.participant_ids);
  h.u64(commit.execution ? 1 : 0);
  h.u64(commit.keep_turns);
  list(commit.cuts);
  list(commit.dead_progress);
  h.u64(commit.parent);
  return h.value() == 0 ? 1 : h.value();
}

bool commitWins(const ReplanCommit& a, const ReplanCommit& b) {
  if (a.dead_ids.size() != b.dead_ids.size()) return a.dead_ids.size() < b.dead_ids.size();
  if (a.coordinator_id != b.coordinator_id) return a.coordinator_id < b.coordinator_id;
  return false;
}

}  // namespace dodge::agent
