#pragma once
// DODGE: the learned, decentralized planner of Y. Liu, J. Hu, W. Dong, "Decentralized Coverage
// Path Planning with Reinforcement Learning and Dual Guidance" (Algorithm 1 with the policy of
// section IV). Robots expand their subareas round by round in id order with the trained policy
// until the free cells are covered; a cell claimed twice is then kept in one subarea where the
// others stay connected without it (overlap_trim.hpp), and border cells move from larger to
// smaller neighbouring subareas (balance.hpp). Each robot could run this itself from
// the shared choices; here one process plays all of them, which gives the same plan.

#include <filesystem>
#include <memory>

#include "dodge/plan/planner.hpp"
#include "dodge/policy/episode.hpp"
#include "dodge/policy/policy_file.hpp"

namespace dodge::plan {

struct DodgeOptions {
  std::filesystem::path policy;  // empty: policy::defaultPolicyPath()
  bool sample = false;           // draw actions from the policy (seeded) instead of greedy decoding
  bool keep_overlap = false;     // true: the policy's subareas as chosen; false: trimOverlaps after
  bool balance = true;           // balanceSubareas after (balance.hpp); false: the policy's sizes
  int threads = 1;               // for each decision (policy::PolicyNet::setThreads); same plan for any count
};

class DodgePlanner final : public Planner {
 public:
  // Loads and verifies the policy; throws dodge::InputError naming the file when it is bad.
  explicit DodgePlanner(DodgeOptions options = {});

  std::string_view name() const override { return "dodge"; }
  // Robot k gets id k (the occupancy slot); throws PlanningError beyond the policy's C_l robots.
  // Subareas are connected and hold their starts. The policy may claim a cell twice; unless
  // keep_overlap is set, trimOverlaps (overlap_trim.hpp) then keeps it in one holder where it can;
  // unless balance is off, balanceSubareas (balance.hpp) evens out the sizes.
  Partition plan(const Problem& problem) const override;

  const policy::LoadedPolicy& policy() const { return policy_; }

 private:
  DodgeOptions options_;
  policy::LoadedPolicy policy_;
};

}  // namespace dodge::plan
