#include "dodge/policy/episode.hpp"

#include <cmath>
#include <stdexcept>

namespace dodge::policy {

template <typename T>
int pickAction(VectorIn<T> p, int lazy_action, bool force_expand, Decoding decoding, Rng* rng) {
  const int last = force_expand ? lazy_action - 1 : lazy_action;
  if (decoding == Decoding::kGreedy) {
    int action = 0;
    for (int a = 1; a <= last; ++a) {
      if (p(a) > p(action)) action = a;
    }
    return action;
  }
  T total = 0;
  for (int a = 0; a <= last; ++a) total += p(a);
  const T u = static_cast<T>(rng->unit()) * total;
  T acc = 0;
  for (int a = 0; a <= last; ++a) {
    acc += p(a);
    if (u < acc) return a;
  }
  return last;
}

template <typename T>
EpisodeRunner<T>::EpisodeRunner(const PolicyConfig& config) : config_(config), net_(config) {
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
  const int f = env.featureDim();
  node_features_.resize(static_cast<std::size_t>(f));
  env.nodeFeatures(robot, node, node_features_);
  const auto s = static_cast<std::size_t>(chain.steps);
  if (chain.fed.size() <= s) {
    chain.fed.resize(s + 1);
    chain.states.resize(s + 1);
    chain.caches.resize(s + 1);
    chain.inputs.resize(s + 1);
  }
  auto& x = chain.fed[s];
  if (x.size() != f) x.resize(f);
  for (int k = 0; k < f; ++k) x(k) = static_cast<T>(node_features_[static_cast<std::size_t>(k)]);
  const LstmState<T>& prev = s == 0 ? zero_ : chain.states[s - 1];
  net_.subareaStep(params, x, prev, chain.states[s], chain.caches[s], chain.inputs[s]);
  ++chain.steps;
}

template <typename T>
void EpisodeRunner<T>::play(const PolicyParams<T>& params, CoverageEnv& env, Decoding decoding, Rng* rng, bool record) {
  if (decoding == Decoding::kSample && rng == nullptr) throw std::invalid_argument("play: sampling needs an rng");
  const int m = env.robots();
  chains_.resize(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) {
    auto& chain = chains_[static_cast<std::size_t>(r)];
    chain.steps = 0;
    chain.decisions.clear();
    feed(params, chain, env, r, env.start(r));  // T_s^0: the initial node
  }
  robot_of_.clear();
  action_of_.clear();
  decisions_ = 0;
  lazy_decisions_ = 0;
  recorded_ = record;
  int lazy_streak = 0;  // consecutive lazy decisions while cells are uncovered
  while (!env.done()) {
    const int robot = env.currentRobot();
    auto& chain = chains_[static_cast<std::size_t>(robot)];
    Observation<T>& obs = record ? observationSlot(decisions_) : scratch_obs_;
    observe(env, robot, config_.use_hg, obs);
    net_.forward(params, obs, chain.states[static_cast<std::size_t>(chain.steps - 1)].c);
    const auto p = net_.probs();
    const int lazy = obs.lazyAction();
    // Deployment only: after a whole round of lazy choices, expanding is forced.
    const bool force = !env.config().training_horizon && lazy_streak >= m && lazy > 0;
    const int action = pickAction<T>(p, lazy, force, decoding, rng);
    const int node = obs.node(action, env.lazyNode());
    if (record) {
      robot_of_.push_back(robot);
      action_of_.push_back(action);
      chain.decisions.push_back(decisions_);
    }
    ++decisions_;
    if (action == lazy) {
      ++lazy_decisions_;
      ++lazy_streak;
    } else {
      lazy_streak = 0;
    }
    env.step(node);
    feed(params, chain, env, robot, node);
  }
}

template <typename T>
T EpisodeRunner<T>::gradient(const PolicyParams<T>& params, std::span<const T> coef, PolicyParams<T>& grad) {
  if (!recorded_) throw std::logic_error("gradient: the last episode was not recorded");
  T total = 0;
  const int d = config_.d;
  if (dlogits_.size() < 1) dlogits_.resize(1);
  for (std::size_t r = 0; r < chains_.size(); ++r) {
    if (coef[r] == T(0)) continue;
    auto& chain = chains_[r];
    dstate_.h.setZero(d);
    dstate_.c.setZero(d);
    for (std::size_t t = chain.decisions.size(); t-- > 0;) {
      const int decision = chain.decisions[t];
      const Observation<T>& obs = observations_[static_cast<std::size_t>(decision)];
      net_.forward(params, obs, chain.states[t].c);
      const auto p = net_.probs();
      const int a = action_of_[static_cast<std::size_t>(decision)];
      total += -coef[r] * std::log(p(a));
      const Index actions = p.size();
      if (dlogits_.size() < actions) dlogits_.resize(std::max<Index>(actions, 2 * dlogits_.size()));
      auto dl = dlogits_.head(actions);
      dl = coef[r] * p;  // d(-coef log p_a)/dlogits = coef (p - onehot_a)
      dl(a) -= coef[r];
      dquery_.setZero();
      net_.backward(params, obs, chain.states[t].c, dl, grad, dquery_);
      dstate_.c += dquery_;
      // LSTM step t made states[t] from states[t - 1] (zeros before the first step).
      const LstmState<T>& prev = t == 0 ? zero_ : chain.states[t - 1];
      dprev_.h.setZero(d);
      dprev_.c.setZero(d);
      net_.subareaStepBackward(params, chain.fed[t], prev, chain.caches[t], chain.inputs[t], dstate_.h, dstate_.c,
                               dprev_, grad);
      std::swap(dstate_, dprev_);
    }
  }
  return total;
}

template <typename T>
T EpisodeRunner<T>::loss(const PolicyParams<T>& params, std::span<const T> coef) {
  if (!recorded_) throw std::logic_error("loss: the last episode was not recorded");
  T total = 0;
  for (std::size_t r = 0; r < chains_.size(); ++r) {
    if (coef[r] == T(0)) continue;
    auto& chain = chains_[r];
    // Re-run the LSTM chain with these parameters, then each decision.
    for (std::size_t s = 0; s < static_cast<std::size_t>(chain.steps); ++s) {
      const LstmState<T>& prev = s == 0 ? zero_ : chain.states[s - 1];
      net_.subareaStep(params, chain.fed[s], prev, chain.states[s], chain.caches[s], chain.inputs[s]);
    }
    for (std::size_t t = 0; t < chain.decisions.size(); ++t) {
      const int decision = chain.decisions[t];
      net_.forward(params, observations_[static_cast<std::size_t>(decision)], chain.states[t].c);
      total += -coef[r] * std::log(net_.probs()(action_of_[static_cast<std::size_t>(decision)]));
    }
  }
  return total;
}

template int pickAction<float>(VectorIn<float>, int, bool, Decoding, Rng*);
template int pickAction<double>(VectorIn<double>, int, bool, Decoding, Rng*);
template class EpisodeRunner<float>;
template class EpisodeRunner<double>;

}  // namespace dodge::policy
