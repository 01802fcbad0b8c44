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

TEST(ForcedExpansion, ActiveAfterOneLazyChoicePerRobotWhileCandidatesRemain) {
  ForcedExpansion rule;
  rule.record(true);
  rule.record(true);
  EXPECT_FALSE(rule.active(3, 2));
  rule.record(true);
  EXPECT_TRUE(rule.active(3, 2));
  EXPECT_FALSE(rule.active(3, 0));  // nothing to expand into
  rule.record(false);
  EXPECT_FALSE(rule.active(3, 2));
  ForcedExpansion off(false);
  for (int k = 0; k < 5; ++k) off.record(true);
  EXPECT_FALSE(off.active(3, 2));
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

// With the rule active the lazy node is never chosen, however likely.
TEST(DecisionStep, ForcedExpansionMasksTheLazyNode) {
  const PolicyConfig config = tinyConfig();
  const map::CellGrid grid = map::parseTextMap("....\n....\n", "g").grid;
  CoverageEnv env(grid, {0, 7}, {0, 1}, config.envConfig(false));
  Rng init(2);
  PolicyParams<float> params;
  params.initialize(config, init);
  DecisionStep<float> step(config);
  const RowVector<float> query = RowVector<float>::Zero(config.d);
  Observation<float> obs;
  ForcedExpansion rule;
  rule.record(true);
  rule.record(true);
  Rng rng(3);
  for (int k = 0; k < 50; ++k) {
    const int action = step.decide(params, env, 0, query, rule, Decoding::kSample, &rng, obs);
    EXPECT_LT(action, obs.lazyAction());
  }
}

}  // namespace
}  // namespace dodge::policy
