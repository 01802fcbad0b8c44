#pragma once
// One decision of Algorithm 1 of Liu, Hu, Dong, "Decentralized Coverage Path Planning with
// Reinforcement Learning and Dual Guidance", the same code for every decision maker: training
// and the planner (EpisodeRunner), the daemons (agent::PolicyChooser) and the policy file's test
// vectors. A step observes the shared state as the deciding agent sees it, runs the network with
// that agent's subarea-encoder cell state as the query (probabilities by eq. 11), and picks an
// action; its backward is the REINFORCE gradient of that choice (eq. 13).

#include <cstdint>
#include <span>
#include <vector>

#include "dodge/core/rng.hpp"
#include "dodge/policy/environment.hpp"
#include "dodge/policy/policy_net.hpp"

namespace dodge::policy {

enum class Decoding { kGreedy, kSample };

// The action taken from probabilities `p` over an observation's actions (candidates, then the
// lazy node at index `lazy_action`): the most probable (ties to the lowest) or one drawn with
// `rng`, among the actions `allowed` marks (empty: every action). A non-empty mask must allow at
// least one action.
template <typename T>
int pickAction(VectorIn<T> p, std::span<const std::uint8_t> allowed, Decoding decoding, Rng* rng);

// The deployment rule that makes planning end: after a whole round of lazy choices (as many in a
// row as there are robots) with cells still uncovered, the next robot that has a candidate nobody
// holds must expand onto one of those (the lazy node and the held candidates masked out), until
// one does; robots whose candidates are all held choose as usual meanwhile. Some robot always has
// such a candidate while cells are uncovered (every free cell is reachable from a start), but
// should a second whole round pass without an expansion, any candidate is allowed again. The
// first rule (format 1 of this project) forced the next robot in id order onto any of its
// candidates, held or not: at 20x20 and 30x30 a tenth to a half of the policy's overlap came from
// it (README, "The learned policy on its own"). Training needs no such rule (its horizon ends the
// episode), nor do the policy file's test vectors (recorded before the rule could apply): they
// disable it.
class ForcedExpansion {
 public:
  enum class Mode { kNone, kFreeCandidates, kAnyCandidate };
  explicit ForcedExpansion(bool enabled = true) : enabled_(enabled) {}
  // Told every applied choice, of every robot, in the order applied.
  void record(bool lazy) { lazy_streak_ = lazy ? lazy_streak_ + 1 : 0; }
  // What the next decision of a team of `robots` must do, with `candidates` open to it of which
  // `free_candidates` are held by nobody.
  Mode mode(int robots, int candidates, int free_candidates) const {
    if (!enabled_ || lazy_streak_ < robots || candidates == 0) return Mode::kNone;
    if (free_candidates > 0) return Mode::kFreeCandidates;
    return lazy_streak_ >= 2 * robots ? Mode::kAnyCandidate : Mode::kNone;
  }

 private:
  bool enabled_;
  int lazy_streak_ = 0;  // consecutive lazy choices while cells are uncovered
};

// One step of an agent's subarea encoder (section IV-B): the node fed and what came out.
template <typename T>
struct SubareaStep {
  RowVector<T> fed;      // [F] the node's features (all zeros for the lazy node)
  RowVector<T> input;    // [d] their embedding, the LSTM's input
  LstmCache<T> cache;
  LstmState<T> state;    // after this step; its c is the decoder's query
};

template <typename T>
class DecisionStep {
 public:
  explicit DecisionStep(const PolicyConfig& config);

  // Feeds `node` (as `robot` sees it) to `robot`'s subarea encoder: prev -> step.state.
  void feed(const PolicyParams<T>& params, const CoverageEnv& env, int robot, int node, const LstmState<T>& prev,
            SubareaStep<T>& step);

  // Observes `env` for `robot` into `obs` and runs the network with `query`; probs() is then
  // pi over obs's actions (candidates, then lazy).
  void evaluate(const PolicyParams<T>& params, const CoverageEnv& env, int robot, RowVectorIn<T> query,
                Observation<T>& obs);
  // evaluate(), then the action picked by `decoding` (pickAction), masked as `rule` says.
  int decide(const PolicyParams<T>& params, const CoverageEnv& env, int robot, RowVectorIn<T> query,
             const ForcedExpansion& rule, Decoding decoding, Rng* rng, Observation<T>& obs);
  auto probs() const { return net_.probs(); }

  // -coef * log pi(action) on a recorded observation, and its gradient: grad +=, dquery +=.
  // Re-runs the forward pass, so the network's buffers hold this decision afterwards.
  T logProbGradient(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query, int action,
                    T coef, PolicyParams<T>& grad, RowVectorOut<T> dquery);
  // -coef * log of the probability of choosing any action of `labels` (a non-empty subset of the
  // recorded observation's actions), and its gradient: grad +=, dquery +=.
  T labelSetGradient(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query,
                     std::span<const int> labels, T coef, PolicyParams<T>& grad, RowVectorOut<T> dquery);
  // The same loss alone (for gradient checks).
  T logProbLoss(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query, int action, T coef);

  PolicyNet<T>& net() { return net_; }

 private:
  // Forward, logitGradient(p, dlogits) (dlogits zeroed; returns the loss), backward.
  template <typename LogitGradient>
  T backwardFromLogits(const PolicyParams<T>& params, const Observation<T>& obs, RowVectorIn<T> query,
                       PolicyParams<T>& grad, RowVectorOut<T> dquery, LogitGradient&& logitGradient);
  PolicyNet<T> net_;
  std::vector<float> node_features_;
  Vector<T> dlogits_;
  std::vector<std::uint8_t> allowed_;
};

}  // namespace dodge::policy
