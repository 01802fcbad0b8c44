#pragma once
// A robot's own decision maker in Algorithm 1 of Liu, Hu, Dong, "Decentralized Coverage Path
// Planning with Reinforcement Learning and Dual Guidance": at its turn it picks one of its
// candidate cells C_i^t (eq. 2) or the lazy node, reading only its replica of the shared state.

#include <memory>
#include <vector>

#include "dodge/config/mission.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/policy/decision_step.hpp"
#include "dodge/policy/environment.hpp"
#include "dodge/policy/policy_file.hpp"
#include "dodge/policy/policy_net.hpp"

namespace dodge::agent {

class ChoicePolicy {
 public:
  virtual ~ChoicePolicy();

  // The replica's configuration this chooser reads (feature layout, C_l, lookahead); the
  // protocol builds its replica with it, deployment mode (training_horizon off) forced.
  virtual policy::EnvConfig envConfig() const = 0;
  // `robot`'s action on `env` when it is `robot`'s turn (env.currentRobot() == robot): one of
  // env.candidates(robot) or env.lazyNode(). Must return a legal action.
  virtual int choose(const policy::CoverageEnv& env, int robot) = 0;
  // Told every applied choice of every robot, in the order applied, right after env.step(node).
  virtual void observe(const policy::CoverageEnv& env, int robot, int node) = 0;

 protected:
  ChoicePolicy() = default;
};

// For tests: the lowest candidate nobody holds, else the lowest candidate, else lazy.
class FirstCandidateChooser final : public ChoicePolicy {
 public:
  explicit FirstCandidateChooser(policy::EnvConfig config = {}) : config_(config) {}
  policy::EnvConfig envConfig() const override { return config_; }
  int choose(const policy::CoverageEnv& env, int robot) override;
  void observe(const policy::CoverageEnv&, int, int) override {}

 private:
  policy::EnvConfig config_;
  std::vector<int> candidates_;
};

// The trained DODGE policy for one robot: keeps that robot's subarea-encoder LSTM (fed its
// start at construction, then its own choices only) and decides with policy::DecisionStep, the
// step training uses, under the same policy::ForcedExpansion rule, so planning always ends.
class PolicyChooser final : public ChoicePolicy {
 public:
  // `env` is the replica the chooser will be asked about (for the start's features); `robot`
  // is this robot's index in it.
  // `planning` (the mission's planning section) overrides the policy file's f and gamma of
  // eq. (10); with greedy off, actions are sampled, seeded by planning.seed and the robot's id.
  // `threads` per decision (PolicyNet::setThreads): the choices are the same for any count.
  PolicyChooser(std::shared_ptr<const policy::LoadedPolicy> loaded, const policy::CoverageEnv& env, int robot,
                const config::PlanningOptions& planning = {}, int threads = 1);

  policy::EnvConfig envConfig() const override { return config_.envConfig(false); }
  int choose(const policy::CoverageEnv& env, int robot) override;
  void observe(const policy::CoverageEnv& env, int robot, int node) override;

 private:
  void feed(const policy::CoverageEnv& env, int node);

  std::shared_ptr<const policy::LoadedPolicy> loaded_;
  int robot_;
  policy::PolicyConfig config_;
  bool greedy_;
  Rng rng_;
  policy::DecisionStep<float> step_;
  policy::Observation<float> obs_;
  policy::LstmState<float> state_;
  policy::SubareaStep<float> next_;
  policy::ForcedExpansion forced_;
};

}  // namespace dodge::agent
