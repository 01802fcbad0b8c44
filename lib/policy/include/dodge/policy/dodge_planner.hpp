#pragma once
// DODGE: the learned, decentralized planner of Y. Liu, J. Hu, W. Dong, "Decentralized Coverage
// Path Planning with Reinforcement Learning and Dual Guidance" (Algorithm 1 with the policy of
// section IV). Robots expand their subareas round by round (in the policy's turn order,
// environment.hpp) with the trained policy until the free cells are covered; a cell claimed
// twice is then kept in one subarea where the others stay connected without it
// (overlap_trim.hpp), and border cells move from larger to smaller neighbouring subareas
// (balance.hpp). Each robot could run this itself from
// the shared choices; here one process plays all of them, which gives the same plan.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "dodge/plan/balance.hpp"
#include "dodge/plan/blocks.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/plan/registry.hpp"
#include "dodge/policy/episode.hpp"
#include "dodge/policy/policy_file.hpp"

namespace dodge::policy {

struct DodgeOptions {
  std::filesystem::path policy;  // empty: defaultPolicyPath()
  bool sample = false;           // draw actions from the policy (seeded) instead of greedy decoding
  plan::PostPass post_pass = {}; // trim and balance after the last round
  int threads = 1;               // for each decision (PolicyNet::setThreads); same plan for any count
  // Deployment-time changes to what the policy file says, for experiments (the weights were
  // trained with the file's values): gamma and f of eq. (10), and whether held candidates are
  // guided.
  std::optional<double> gamma = std::nullopt;
  std::optional<int> lookahead = std::nullopt;       // a fixed f (replaces lookahead_side)
  std::optional<int> lookahead_side = std::nullopt;  // f from the grid's size (EnvConfig)
  std::optional<TurnOrder> turn_order = std::nullopt;
  std::optional<bool> guide_held = std::nullopt;
  std::optional<bool> lazy_with_free = std::nullopt;
  // Block size of the coarse grid the policy plans on (plan/blocks.hpp): 0 picks it from the map
  // (autoBlockSize), 1 is the cell-level planner.
  int block = 0;
};

class DodgePlanner final : public plan::Planner {
 public:
  // Loads and verifies the policy; throws dodge::InputError naming the file when it is bad.
  explicit DodgePlanner(DodgeOptions options = {});

  std::string_view name() const override { return "dodge"; }
  // Robot k gets id k (the occupancy slot); a team larger than the policy's C_l has each robot
  // see itself and its C_l - 1 nearest peers (EnvConfig::wide_teams).
  // Subareas are connected and hold their starts. The policy may claim a cell twice; the post
  // pass (balance.hpp) then keeps it in one holder where it can and evens out the sizes, as
  // options.post_pass says.
  plan::Partition plan(const plan::Problem& problem) const override;

  // The policy's episode up to its training horizon N (environment.hpp): what training scores.
  // A choice before N that claims nothing is lazy, with or without a candidate nobody holds
  // ("enclosed": every cell next to the subarea is held or blocked). On the grid it plans on.
  struct HorizonReport {
    int horizon = 0;               // N, in rounds
    int uncovered = 0;             // free cells nobody held after round N (0 if covered before)
    int lazy_enclosed = 0;         // lazy choices before N with no free candidate
    int lazy_free = 0;             // lazy choices before N with one
    int overlap_claims = 0;        // claims before N onto cells another robot held
    int claims = 0;                // claims before N
  };
  // What plan() does, with what the policy chose before the post-passes.
  struct Detail {
    int block = 1;                 // the block size used (chooseBlockSize)
    plan::Partition coarse;        // the policy's subareas on the coarse grid (cells when block is 1)
    plan::Partition chosen;        // projected onto cells (plan/blocks.hpp), before the post-passes
    int handed_over = 0;           // cells the projection gave to a neighbour
    HorizonReport horizon;
    plan::PostPassResult post;     // what the post-passes did
    plan::Partition partition;     // the result, as plan() returns it
  };
  // `progress`, when given, is called after each decision with the free cells (of the grid the
  // policy plans on) still uncovered and their total.
  Detail planDetail(const plan::Problem& problem, const std::function<void(int uncovered, int total)>& progress = {}) const;
  int blockSize(const plan::Problem& problem) const;

  const LoadedPolicy& policy() const { return policy_; }

 private:
  DodgeOptions options_;
  LoadedPolicy policy_;
};

// "auto" -> 0, "N" -> N for N in [1, 4096]; else UsageError naming `field`.
int parseBlockSize(const std::string& text, const std::string& field);

// Registers "dodge" with its options: policy FILE, sample, threads T, keep-overlap, no-balance,
// gamma G, lookahead F, lookahead-side S, guide-held yes|no, block auto|N.
void registerDodgePlanner(plan::PlannerRegistry& registry);

}  // namespace dodge::policy
