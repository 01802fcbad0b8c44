#include "dodge/plan/dodge_planner.hpp"

#include <numeric>

#include "dodge/core/error.hpp"
#include "dodge/plan/balance.hpp"

namespace dodge::plan {

DodgePlanner::DodgePlanner(DodgeOptions options)
    : options_(std::move(options)),
      policy_(policy::loadPolicy(options_.policy.empty() ? policy::defaultPolicyPath() : options_.policy)) {
  if (options_.threads < 1) throw UsageError("--threads: expected at least 1, found " + std::to_string(options_.threads));
}

Partition DodgePlanner::plan(const Problem& problem) const {
  // CoverageEnv's constructor runs validateProblem (the rest of the checks) on the grid.
  if (problem.grid == nullptr) throw PlanningError("plan: no grid given");
  const int m = static_cast<int>(problem.starts.size());
  if (m > policy_.config.max_robots) {
    throw PlanningError("plan: robots: the policy " + policy_.source + " handles at most " +
                        std::to_string(policy_.config.max_robots) + " robots (C_l), found " + std::to_string(m));
  }
  std::vector<int> ids(static_cast<std::size_t>(m));
  std::iota(ids.begin(), ids.end(), 0);
  policy::CoverageEnv env(*problem.grid, problem.starts, ids, policy_.config.envConfig(false));
  policy::EpisodeRunner<float> runner(policy_.config);
  runner.net().setThreads(options_.threads);
  Rng rng(problem.seed);
  runner.play(policy_.params, env, options_.sample ? policy::Decoding::kSample : policy::Decoding::kGreedy, &rng, false);
  Partition partition = env.partition();
  runPostPass(*problem.grid, problem.starts, partition, PostPass{!options_.keep_overlap, options_.balance});
  return partition;
}

}  // namespace dodge::plan
