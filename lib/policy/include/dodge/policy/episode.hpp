#pragma once
// One episode of Algorithm 1 played by the policy, and the REINFORCE gradient of what it chose.
// The rollout keeps, per decision, the observation, the robot and the action; per robot, the
// subarea encoder's LSTM chain. The backward pass recomputes each decision's forward (cheaper
// in memory than keeping every encoder activation) and runs back-propagation through time along
// each robot's LSTM chain: decision t's query is the cell state after t + 1 LSTM steps (the
// start node first, then each chosen node, or zeros for the lazy node).

#include <functional>
#include <span>
#include <vector>

#include "dodge/core/rng.hpp"
#include "dodge/policy/decision_step.hpp"
#include "dodge/policy/environment.hpp"
#include "dodge/policy/policy_net.hpp"

namespace dodge::policy {

template <typename T>
class EpisodeRunner {
 public:
  explicit EpisodeRunner(const PolicyConfig& config);

  // Plays `env` to its end. kSample draws each action from the policy with `rng`; kGreedy takes
  // the most probable one (ties to the lowest action). With `record`, keeps what gradient()
  // needs. In deployment (no horizon) the ForcedExpansion rule applies, so an episode always
  // ends. `after_step`, when given, sees the environment after each decision (progress reports).
  void play(const PolicyParams<T>& params, CoverageEnv& env, Decoding decoding, Rng* rng, bool record,
            const std::function<void(const CoverageEnv&)>& after_step = {});

  // Adds to `grad` the gradient of  L = sum_r coef[r] * sum_t -log pi(a_rt)  over the recorded
  // decisions (REINFORCE with coef[r] = R - b for the robots that learn, 0 for the others).
  // Returns L.
  T gradient(const PolicyParams<T>& params, std::span<const T> coef, PolicyParams<T>& grad);
  // Adds to `grad` the gradient of  L = coef[r] * sum_t -log pi(labels[t])  over the recorded
  // decisions, where pi(E) is the probability of choosing any action of E (a non-empty set of
  // decision t's actions): imitation of a teacher's choices (TrainOptions::teacher). Returns L.
  T labelGradient(const PolicyParams<T>& params, std::span<const std::vector<int>> labels, std::span<const T> coef,
                  PolicyParams<T>& grad);
  // L alone, by replaying the recorded decisions (for gradient checks).
  T loss(const PolicyParams<T>& params, std::span<const T> coef);

  int decisions() const { return decisions_; }
  // Of the last recorded episode: decision t's robot (index), action and observation.
  int robotOf(int decision) const { return robot_of_[static_cast<std::size_t>(decision)]; }
  int actionOf(int decision) const { return action_of_[static_cast<std::size_t>(decision)]; }
  const Observation<T>& observation(int decision) const { return observations_[static_cast<std::size_t>(decision)]; }
  int lazyDecisions() const { return lazy_decisions_; }
  PolicyNet<T>& net() { return step_.net(); }

 private:
  struct RobotChain {
    std::vector<SubareaStep<T>> steps;  // steps[s]: LSTM step s (the start node first)
    std::vector<int> decisions;         // decision indices of this robot, in order
    int count = 0;                      // steps used in this episode
  };
  void feed(const PolicyParams<T>& params, RobotChain& chain, const CoverageEnv& env, int robot, int node);
  // The state before step s of a chain (zeros before the first).
  const LstmState<T>& before(const RobotChain& chain, std::size_t s) const { return s == 0 ? zero_ : chain.steps[s - 1].state; }
  Observation<T>& observationSlot(int decision);
  // Back-propagation through each robot's chain of the recorded episode, with robot r's decision
  // gradients from decisionGradient(decision, query, coef[r], dquery), which returns its loss.
  template <typename DecisionGradient>
  T backprop(const PolicyParams<T>& params, std::span<const T> coef, PolicyParams<T>& grad,
             DecisionGradient&& decisionGradient);

  PolicyConfig config_;
  DecisionStep<T> step_;
  std::vector<Observation<T>> observations_;  // reused across episodes
  std::vector<int> robot_of_;
  std::vector<int> action_of_;
  std::vector<RobotChain> chains_;
  Observation<T> scratch_obs_;
  LstmState<T> zero_;
  LstmState<T> dstate_, dprev_;
  RowVector<T> dquery_;
  int decisions_ = 0;
  int lazy_decisions_ = 0;
  bool recorded_ = false;
};

}  // namespace dodge::policy
