#include "dodge/policy/decision_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dodge::policy {

template <typename T>
int pickAction(VectorIn<T> p, std::span<const std::uint8_t> allowed, Decoding decoding, Rng* rng) {
  const auto n = static_cast<int>(p.size());
  const auto ok = [&](int a) { return allowed.empty() || allowed[static_cast<std::size_t>(a)] != 0; };
  if (decoding == Decoding::kGreedy) {
    int action = -1;
    for (int a = 0; a < n; ++a) {
      if (ok(a) && (action < 0 || p(a) > p(action))) action = a;
    }
    return action;
  }
  T total = 0;
  int last = -1;
  for (int a = 0; a < n; ++a) {
    if (!ok(a)) continue;
    total += p(a);
    last = a;
  }
  const T u = static_cast<T>(rng->unit()) * total;
  T acc = 0;
  for (int a = 0; a < n; ++a) {
    if (!ok(a)) continue;
    acc += p(a);
    if (u < acc) return a;
  }
  return last;
}

template <typename T>
DecisionStep<T>::DecisionStep(const PolicyConfig& config)
    : net_(config), node_features_(static_cast<std::size_t>(config.featureDim())) {}

template <typename T>
void DecisionStep<T>::feed(const PolicyParams<T>& params, const CoverageEnv& env, int robot, int node,
                           const LstmState<T>& prev, SubareaStep<T>& step) {
  const int f = env.featureDim();
  node_features_.resize(static_cast<std::size_t>(f));
  env.nodeFeatures(robot, node, node_features_);
  if (step.fed.size() != f) step.fed.resize(f);
  for (int k = 0; k < f; ++k) step.fed(k) = static_cast<T>(node_features_[static_cast<std::size_t>(k)]);
  net_.subareaStep(params, step.fed, prev, step.state, step.cache, step.input);
}

template <typename T>
void DecisionStep<T>::evaluate(const PolicyParams<T>& params, const CoverageEnv& env, int robot,
                               RowVectorIn<T> query, Observation<T>& obs) {
  observe(env, robot, net_.config(), obs);
  net_.forward(params, obs, query);
}

template <typename T>
int DecisionStep<T>::decide(const PolicyParams<T>& params, const CoverageEnv& env, int robot, RowVectorIn<T> query,
                            const ForcedExpansion& rule, Decoding decoding, Rng* rng, Observation<T>& obs) {
  evaluate(params, env, robot, query, obs);
  const int lazy = obs.lazyAction();
  const int free_candidates = static_cast<int>(std::count(obs.candidate_free.begin(), obs.candidate_free.end(), 1));
  auto mode = rule.mode(env.robots(), lazy, free_candidates);
  // Without lazy_with_free the lazy node is open only to a robot with no free candidate.
  if (mode == ForcedExpansion::Mode::kNone && free_candidates > 0 && !net_.config().lazy_with_free) {
    mode = ForcedExpansion::Mode::kFreeCandidates;
  }
  if (mode == ForcedExpansion::Mode::kNone) return pickAction<T>(net_.probs(), {}, decoding, rng);
  allowed_.assign(static_cast<std::size_t>(obs.actions()), 0);
  for (int a = 0; a < lazy; ++a) {
    const bool free = obs.candidate_free[static_cast<std::size_t>(a)] != 0;
    allowed_[static_cast<std::size_t>(a)] = mode == ForcedExpansion::Mode::kAnyCandidate || free ? 1 : 0;
  }
  return pickAction<T>(net_.probs(), allowed_, decoding, rng);
}

template <typename T>
template <typename LogitGradient>
T DecisionStep<T>::backwardFromLogits(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query,
                                      PolicyParams<T>& grad, RowVectorOut<T> dquery, LogitGradient&& logitGradient) {
  net_.forward(params, obs, query);
  const auto p = net_.probs();
  const Index actions = p.size();
  if (dlogits_.size() < actions) dlogits_.resize(std::max<Index>(actions, 2 * dlogits_.size()));
  auto dl = dlogits_.head(actions);
  dl.setZero();
  const T loss = logitGradient(p, dl);
  net_.backward(params, obs, query, dl, grad, dquery);
  return loss;
}

template <typename T>
T DecisionStep<T>::logProbGradient(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query,
                                   int action, T coef, PolicyParams<T>& grad, RowVectorOut<T> dquery) {
  return backwardFromLogits(params, obs, query, grad, dquery, [&](VectorIn<T> p, VectorOut<T> dl) {
    // d(-coef log p_a)/dlogits: the gradient of (-coef) log p_a.
    logProbBackward<T>(p, net_.actionList(), action, -coef, dl);
    return -coef * std::log(p(action));
  });
}

template <typename T>
T DecisionStep<T>::labelSetGradient(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query,
                                    std::span<const int> labels, T coef, PolicyParams<T>& grad, RowVectorOut<T> dquery) {
  return backwardFromLogits(params, obs, query, grad, dquery, [&](VectorIn<T> p, VectorOut<T> dl) {
    const T mass = labelSetBackward<T>(p, net_.actionList(), labels, -coef, dl);
    return -coef * std::log(std::max(mass, std::numeric_limits<T>::min()));
  });
}

template <typename T>
T DecisionStep<T>::logProbLoss(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query,
                               int action, T coef) {
  net_.forward(params, obs, query);
  return -coef * std::log(net_.probs()(action));
}

template int pickAction<float>(VectorIn<float>, std::span<const std::uint8_t>, Decoding, Rng*);
template int pickAction<double>(VectorIn<double>, std::span<const std::uint8_t>, Decoding, Rng*);
template class DecisionStep<float>;
template class DecisionStep<double>;

}  // namespace dodge::policy
