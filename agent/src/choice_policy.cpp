#include "dodge/agent/choice_policy.hpp"

namespace dodge::agent {

ChoicePolicy::~ChoicePolicy() = default;

int FirstCandidateChooser::choose(const policy::CoverageEnv& env, int robot) {
  env.candidates(robot, candidates_);
  for (const int cell : candidates_) {
    if (env.holders(cell) == 0) return cell;
  }
  return candidates_.empty() ? env.lazyNode() : candidates_.front();
}

namespace {

policy::PolicyConfig withPlanning(policy::PolicyConfig config, const config::PlanningOptions& planning) {
  if (planning.lookahead) {
    config.lookahead = *planning.lookahead;
    config.lookahead_side = 0;  // the mission's f is a fixed one
  }
  if (planning.gamma) config.gamma = *planning.gamma;
  return config;
}

}  // namespace

PolicyChooser::PolicyChooser(std::shared_ptr<const policy::LoadedPolicy> loaded, const policy::CoverageEnv& env,
                             int robot, const config::PlanningOptions& planning, int threads)
    : loaded_(std::move(loaded)),
      robot_(robot),
      config_(withPlanning(loaded_->config, planning)),
      greedy_(planning.greedy),
      // Each robot samples from its own stream: the seed and its id, so a plan replays exactly.
      rng_(streamSeed(planning.seed, static_cast<std::uint64_t>(env.id(robot)))),
      step_(config_) {
  step_.net().setThreads(threads);
  state_.reset(config_.d);
  feed(env, env.start(robot));  // T_i^0: the initial node
}

void PolicyChooser::feed(const policy::CoverageEnv& env, int node) {
  step_.feed(loaded_->params, env, robot_, node, state_, next_);
  std::swap(state_, next_.state);
}

int PolicyChooser::choose(const policy::CoverageEnv& env, int robot) {
  const policy::Decoding decoding = greedy_ ? policy::Decoding::kGreedy : policy::Decoding::kSample;
  const int action = step_.decide(loaded_->params, env, robot, state_.c, forced_, decoding, &rng_, obs_);
  return obs_.node(action, env.lazyNode());
}

void PolicyChooser::observe(const policy::CoverageEnv& env, int robot, int node) {
  forced_.record(node == env.lazyNode());
  if (robot == robot_) feed(env, node);
}

}  // namespace dodge::agent
