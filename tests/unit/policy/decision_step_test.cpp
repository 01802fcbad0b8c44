#include "dodge/policy/decision_step.hpp"

#include <gtest/gtest.h>

#include "dodge/map/map_io.hpp"

namespace dodge::policy {
namespace {

PolicyConfig tinyConfig() {
  PolicyConfig c;
  c.d = 8;
  c.d_ff = 6;
  c.blocks = 2;
  c.max_robots = 4;
  return c;
}

TEST(ForcedExpansion, ActiveAfterOneLazyChoicePerRobotForRobotsWithAFreeCandidate) {
  using Mode = ForcedExpansion::Mode;
  ForcedExpansion rule;
  rule.record(true);
  rule.record(true);
  EXPECT_EQ(rule.mode(3, 2, 1), Mode::kNone);
  rule.record(true);
  EXPECT_EQ(rule.mode(3, 2, 1), Mode::kFreeCandidates);
  EXPECT_EQ(rule.mode(3, 0, 0), Mode::kNone);  // nothing to expand into
  EXPECT_EQ(rule.mode(3, 2, 0), Mode::kNone);  // every candidate held: this robot chooses freely
  rule.record(true);
  rule.record(true);
  rule.record(true);
  EXPECT_EQ(rule.mode(3, 2, 0), Mode::kAnyCandidate);  // a second round without an expansion
  EXPECT_EQ(rule.mode(3, 2, 1), Mode::kFreeCandidates);
  rule.record(false);
  EXPECT_EQ(rule.mode(3, 2, 1), Mode::kNone);
  ForcedExpansion off(false);
  for (int k = 0; k < 10; ++k) off.record(true);
  EXPECT_EQ(off.mode(3, 2, 1), Mode::kNone);
}

TEST(PickAction, ChoosesAmongTheAllowedActionsOnly) {
  Vector<float> p(4);
  p << 0.1F, 0.5F, 0.15F, 0.25F;
  EXPECT_EQ(pickAction<float>(p, {}, Decoding::kGreedy, nullptr), 1);
  const std::vector<std::uint8_t> allowed{1, 0, 1, 0};
  EXPECT_EQ(pickAction<float>(p, allowed, Decoding::kGreedy, nullptr), 2);
  Rng rng(5);
  int seen[4] = {0, 0, 0, 0};
  for (int k = 0; k < 400; ++k) ++seen[pickAction<float>(p, allowed, Decoding::kSample, &rng)];
  EXPECT_EQ(seen[1] + seen[3], 0);
  EXPECT_GT(seen[0], 0);
  EXPECT_GT(seen[2], seen[0]);  // 0.15 against 0.1
}

// The network's probabilities are the masked-softmax layer's over its logits, bit for bit, and a
// decision's gradient is the log-probability layer's pushed through the network.
TEST(DecisionStep, ProbabilitiesAndGradientComeFromTheSoftmaxLayers) {
  const PolicyConfig config = tinyConfig();
  const map::CellGrid grid = map::parseTextMap("....\n.#..\n....\n", "g").grid;
  CoverageEnv env(grid, {0, 11}, {0, 2}, config.envConfig(true));
  Rng init(4);
  PolicyParams<double> params;
  params.initialize(config, init);
  DecisionStep<double> step(config);
  LstmState<double> zero;
  zero.reset(config.d);
  SubareaStep<double> start;
  step.feed(params, env, 0, env.start(0), zero, start);
  Observation<double> obs;
  step.evaluate(params, env, 0, start.state.c, obs);
  ASSERT_GE(obs.actions(), 2);
  const Vector<double> logits = step.net().logits();
  std::vector<int> all(static_cast<std::size_t>(obs.actions()));
  for (int a = 0; a < obs.actions(); ++a) all[static_cast<std::size_t>(a)] = a;
  Vector<double> p(obs.actions());
  maskedSoftmaxForward<double>(logits, all, p);
  EXPECT_EQ(p, Vector<double>(step.probs()));

  PolicyParams<double> grad, expected;
  grad.resize(config);
  expected.resize(config);
  RowVector<double> dquery = RowVector<double>::Zero(config.d);
  RowVector<double> dquery_expected = RowVector<double>::Zero(config.d);
  const double loss = step.logProbGradient(params, obs, start.state.c, 1, 0.7, grad, dquery);
  EXPECT_DOUBLE_EQ(loss, -0.7 * std::log(p(1)));
  Vector<double> dlogits = Vector<double>::Zero(obs.actions());
  logProbBackward<double>(p, all, 1, -0.7, dlogits);
  step.net().backward(params, obs, start.state.c, dlogits, expected, dquery_expected);
  EXPECT_EQ(dquery, dquery_expected);
  EXPECT_EQ(grad.dec_v, expected.dec_v);
  EXPECT_EQ(grad.embed_w, expected.embed_w);
}

// A 2x4 field where robot 0 starts at cell 1 and robot 1 at cell 0: robot 0's candidates are
// 0 (held by robot 1), 2 and 5.
struct HeldCandidateScene {
  map::CellGrid grid = map::parseTextMap("....\n....\n", "g").grid;
  CoverageEnv env{grid, {1, 0}, {0, 1}, tinyConfig().envConfig(false)};
};

template <typename T>
PolicyParams<T> tinyParams(const PolicyConfig& config) {
  Rng init(2);
  PolicyParams<T> params;
  params.initialize(config, init);
  return params;
}

// With the rule active the lazy node and the held candidates are never chosen, however likely.
TEST(DecisionStep, ForcedExpansionMasksTheLazyNodeAndHeldCandidates) {
  const PolicyConfig config = tinyConfig();
  const HeldCandidateScene scene;
  const CoverageEnv& env = scene.env;
  const PolicyParams<float> params = tinyParams<float>(config);
  DecisionStep<float> step(config);
  const RowVector<float> query = RowVector<float>::Zero(config.d);
  Observation<float> obs;
  ForcedExpansion rule;
  rule.record(true);
  rule.record(true);
  Rng rng(3);
  for (int k = 0; k < 50; ++k) {
    const int action = step.decide(params, env, 0, query, rule, Decoding::kSample, &rng, obs);
    ASSERT_EQ(obs.candidates, (std::vector<int>{0, 2, 5}));
    EXPECT_LT(action, obs.lazyAction());
    EXPECT_NE(obs.node(action, env.lazyNode()), 0);
  }
}

// Format 2 (guide_held off) scores a candidate another robot holds by its own attention alone:
// no potential nodes, so its logit is a' (eq. 9); format 1 guides it as every other candidate.
TEST(DecisionStep, HeldCandidatesKeepTheirOwnScoreUnlessGuideHeld) {
  PolicyConfig config = tinyConfig();
  const HeldCandidateScene scene;
  const CoverageEnv& env = scene.env;
  const PolicyParams<double> params = tinyParams<double>(config);
  const RowVector<double> query = RowVector<double>::Zero(config.d);
  for (const bool guide_held : {false, true}) {
    config.guide_held = guide_held;
    DecisionStep<double> step(config);
    Observation<double> obs;
    step.evaluate(params, env, 0, query, obs);
    ASSERT_EQ(obs.candidates, (std::vector<int>{0, 2, 5}));
    const int held_potential = obs.potential_begin[1] - obs.potential_begin[0];
    EXPECT_EQ(held_potential == 0, !guide_held);
    EXPECT_GT(obs.potential_begin[2] - obs.potential_begin[1], 0);  // a free candidate is guided either way
    // Without guidance anywhere the logits are the plain a'.
    PolicyConfig plain = config;
    plain.use_hg = false;
    DecisionStep<double> unguided(plain);
    Observation<double> obs_plain;
    unguided.evaluate(params, env, 0, query, obs_plain);
    if (!guide_held) {
      EXPECT_DOUBLE_EQ(step.net().logits()(0), unguided.net().logits()(0));
    } else {
      EXPECT_NE(step.net().logits()(0), unguided.net().logits()(0));
    }
  }
}

}  // namespace
}  // namespace dodge::policy
