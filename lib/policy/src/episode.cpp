#include "dodge/policy/episode.hpp"

#include <stdexcept>
#include <string>

namespace dodge::policy {

template <typename T>
EpisodeRunner<T>::EpisodeRunner(const PolicyConfig& config) : config_(config), step_(config) {
  zero_.reset(config.d);
  dstate_.reset(config.d);
  dprev_.reset(config.d);
  dquery_.setZero(config.d);
}

template <typename T>
Observation<T>& EpisodeRunner<T>::observationSlot(int decision) {
  if (static_cast<std::size_t>(decision) >= observations_.size()) observations_.resize(static_cast<std::size_t>(decision) + 1);
  return observations_[static_cast<std::size_t>(decision)];
}

template <typename T>
void EpisodeRunner<T>::feed(const PolicyParams<T>& params, RobotChain& chain, const CoverageEnv& env, int robot,
                            int node) {
  const auto s = static_cast<std::size_t>(chain.count);
  if (chain.steps.size() <= s) chain.steps.resize(s + 1);
  step_.feed(params, env, robot, node, before(chain, s), chain.steps[s]);
  ++chain.count;
}

template <typename T>
void EpisodeRunner<T>::play(const PolicyParams<T>& params, CoverageEnv& env, Decoding decoding, Rng* rng, bool record,
                            const std::function<void(const CoverageEnv&)>& after_step) {
  if (decoding == Decoding::kSample && rng == nullptr) throw std::invalid_argument("play: sampling needs an rng");
  const int m = env.robots();
  chains_.resize(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) {
    auto& chain = chains_[static_cast<std::size_t>(r)];
    chain.count = 0;
    chain.decisions.clear();
    feed(params, chain, env, r, env.start(r));  // T_s^0: the initial node
  }
  robot_of_.clear();
  action_of_.clear();
  decisions_ = 0;
  lazy_decisions_ = 0;
  recorded_ = record;
  ForcedExpansion forced(!env.config().training_horizon);
  while (!env.done()) {
    const int robot = env.currentRobot();
    auto& chain = chains_[static_cast<std::size_t>(robot)];
    Observation<T>& obs = record ? observationSlot(decisions_) : scratch_obs_;
    const RowVectorIn<T> query = chain.steps[static_cast<std::size_t>(chain.count - 1)].state.c;
    const int action = step_.decide(params, env, robot, query, forced, decoding, rng, obs);
    const bool lazy = action == obs.lazyAction();
    const int node = obs.node(action, env.lazyNode());
    if (record) {
      robot_of_.push_back(robot);
      action_of_.push_back(action);
      chain.decisions.push_back(decisions_);
    }
    ++decisions_;
    if (lazy) ++lazy_decisions_;
    forced.record(lazy);
    env.step(node);
    feed(params, chain, env, robot, node);
    if (after_step) after_step(env);
  }
}

template <typename T>
template <typename DecisionGradient>
T EpisodeRunner<T>::backprop(const PolicyParams<T>& params, std::span<const T> coef, PolicyParams<T>& grad,
                             DecisionGradient&& decisionGradient) {
  if (!recorded_) throw std::logic_error("gradient: the last episode was not recorded");
  T total = 0;
  const int d = config_.d;
  for (std::size_t r = 0; r < chains_.size(); ++r) {
    if (coef[r] == T(0)) continue;
    auto& chain = chains_[r];
    dstate_.h.setZero(d);
    dstate_.c.setZero(d);
    for (std::size_t t = chain.decisions.size(); t-- > 0;) {
      const auto decision = static_cast<std::size_t>(chain.decisions[t]);
      SubareaStep<T>& step = chain.steps[t];
      dquery_.setZero();
      total += decisionGradient(decision, step.state.c, coef[r], dquery_);
      dstate_.c += dquery_;
      // LSTM step t made steps[t].state from the state before it.
      dprev_.h.setZero(d);
      dprev_.c.setZero(d);
      step_.net().subareaStepBackward(params, step.fed, before(chain, t), step.cache, step.input, dstate_.h, dstate_.c,
                                      dprev_, grad);
      std::swap(dstate_, dprev_);
    }
  }
  return total;
}

template <typename T>
T EpisodeRunner<T>::gradient(const PolicyParams<T>& params, std::span<const T> coef, PolicyParams<T>& grad) {
  return backprop(params, coef, grad, [&](std::size_t decision, RowVectorIn<T> query, T c, RowVectorOut<T> dquery) {
    return step_.logProbGradient(params, observations_[decision], query, action_of_[decision], c, grad, dquery);
  });
}

template <typename T>
T EpisodeRunner<T>::labelGradient(const PolicyParams<T>& params, std::span<const std::vector<int>> labels,
                                  std::span<const T> coef, PolicyParams<T>& grad) {
  if (labels.size() != static_cast<std::size_t>(decisions_)) {
    throw std::invalid_argument("labelGradient: " + std::to_string(labels.size()) + " label sets for " +
                                std::to_string(decisions_) + " decisions");
  }
  return backprop(params, coef, grad, [&](std::size_t decision, RowVectorIn<T> query, T c, RowVectorOut<T> dquery) {
    return step_.labelSetGradient(params, observations_[decision], query, labels[decision], c, grad, dquery);
  });
}

template <typename T>
T EpisodeRunner<T>::loss(const PolicyParams<T>& params, std::span<const T> coef) {
  if (!recorded_) throw std::logic_error("loss: the last episode was not recorded");
  T total = 0;
  for (std::size_t r = 0; r < chains_.size(); ++r) {
    if (coef[r] == T(0)) continue;
    auto& chain = chains_[r];
    // Re-run the LSTM chain with these parameters, then each decision.
    for (std::size_t s = 0; s < static_cast<std::size_t>(chain.count); ++s) {
      SubareaStep<T>& step = chain.steps[s];
      step_.net().subareaStep(params, step.fed, before(chain, s), step.state, step.cache, step.input);
    }
    for (std::size_t t = 0; t < chain.decisions.size(); ++t) {
      const auto decision = static_cast<std::size_t>(chain.decisions[t]);
      total += step_.logProbLoss(params, observations_[decision], chain.steps[t].state.c, action_of_[decision], coef[r]);
    }
  }
  return total;
}

template class EpisodeRunner<float>;
template class EpisodeRunner<double>;

}  // namespace dodge::policy
