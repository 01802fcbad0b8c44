#include "dodge/agent/choice_policy.hpp"

#include "dodge/policy/episode.hpp"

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
  config.lookahead = planning.lookahead;
  config.gamma = planning.gamma;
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
      net_(config_) {
  net_.setThreads(threads);
  state_.reset(config_.d);
  fed_.resize(config_.featureDim());
  node_features_.resize(static_cast<std::size_t>(config_.featureDim()));
  feed(env, env.start(robot));  // T_i^0: the initial node
}

void PolicyChooser::feed(const policy::CoverageEnv& env, int node) {
  env.nodeFeatures(robot_, node, node_features_);
  for (int k = 0; k < fed_.size(); ++k) fed_(k) = node_features_[static_cast<std::size_t>(k)];
  net_.subareaStep(loaded_->params, fed_, state_, next_, cache_, input_);
  std::swap(state_, next_);
}

int PolicyChooser::choose(const policy::CoverageEnv& env, int robot) {
  policy::observe(env, robot, config_.use_hg, obs_);
  net_.forward(loaded_->params, obs_, state_.c);
  const auto p = net_.probs();
  const int lazy = obs_.lazyAction();
  // The forced-expansion rule of EpisodeRunner::play (deployment).
  const bool force = lazy_streak_ >= env.robots() && lazy > 0;
  const int action = policy::pickAction<float>(p, lazy, force, greedy_ ? policy::Decoding::kGreedy : policy::Decoding::kSample,
                                               &rng_);
  return obs_.node(action, env.lazyNode());
}

void PolicyChooser::observe(const policy::CoverageEnv& env, int robot, int node) {
  lazy_streak_ = node == env.lazyNode() ? lazy_streak_ + 1 : 0;
  if (robot == robot_) feed(env, node);
}

}  // namespace dodge::agent
