// The whole REINFORCE loss of an episode, through heuristic guidance, the decoder, every encoder
// block, the embedding and the LSTM chain (back-propagation through time), against central
// finite differences in double precision.
#include "dodge/policy/episode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"

namespace dodge::policy {
namespace {

PolicyConfig tinyConfig(bool hg) {
  PolicyConfig c;
  c.d = 8;
  c.d_ff = 6;
  c.blocks = 2;
  c.max_robots = 4;
  c.use_hg = hg;
  return c;
}

void checkWholeLossGradient(bool hg) {
  const PolicyConfig config = tinyConfig(hg);
  const map::CellGrid grid = map::parseTextMap("....\n.#..\n....\n..#.\n", "g").grid;
  Rng init(5);
  PolicyParams<double> params;
  params.initialize(config, init);
  // Non-zero biases and gains away from 1 so every path carries gradient.
  params.forEachTensor([&](const std::string&, double* data, std::size_t n, const std::vector<int>&) {
    for (std::size_t i = 0; i < n; ++i) data[i] += 0.1 * (2.0 * init.unit() - 1.0);
  });
  CoverageEnv env(grid, {0, 15}, {3, 1}, config.envConfig(true));
  EpisodeRunner<double> runner(config);
  Rng rng(9);
  runner.play(params, env, Decoding::kSample, &rng, true);
  ASSERT_GT(runner.decisions(), 6);
  const std::vector<double> coef{0.7, -1.3};
  PolicyParams<double> grad;
  grad.resize(config);
  const double l0 = runner.gradient(params, coef, grad);
  EXPECT_NEAR(runner.loss(params, coef), l0, 1e-12);

  double worst = 0.0;
  int checked = 0;
  Rng pick(11);
  PolicyParams<double> probe = params;
  std::vector<double*> probe_tensors;
  std::vector<const double*> grad_tensors;
  std::vector<std::size_t> sizes;
  std::vector<std::string> names;
  probe.forEachTensor([&](const std::string& name, double* data, std::size_t n, const std::vector<int>&) {
    probe_tensors.push_back(data);
    sizes.push_back(n);
    names.push_back(name);
  });
  grad.forEachTensor([&](const std::string&, const double* data, std::size_t, const std::vector<int>&) {
    grad_tensors.push_back(data);
  });
  for (std::size_t t = 0; t < probe_tensors.size(); ++t) {
    for (int s = 0; s < 6; ++s) {
      const auto i = static_cast<std::size_t>(pick.below(sizes[t]));
      double* x = probe_tensors[t] + i;
      const double saved = *x;
      const double h = 1e-6;
      *x = saved + h;
      const double up = runner.loss(probe, coef);
      *x = saved - h;
      const double down = runner.loss(probe, coef);
      *x = saved;
      const double numeric = (up - down) / (2 * h);
      const double analytic = grad_tensors[t][i];
      const double err = std::abs(numeric - analytic) / std::max(1e-4, std::abs(numeric) + std::abs(analytic));
      worst = std::max(worst, err);
      ++checked;
      EXPECT_LT(err, 1e-5) << names[t] << "[" << i << "]: analytic " << analytic << ", numeric " << numeric;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(EpisodeRunner, WholeLossGradientMatchesFiniteDifferences) { checkWholeLossGradient(true); }
TEST(EpisodeRunner, WholeLossGradientWithoutGuidance) { checkWholeLossGradient(false); }

// With each decision's label set the action it took, the imitation gradient is REINFORCE's with
// the same coefficients; with every action in the set there is nothing to learn.
TEST(EpisodeRunner, LabelGradientOfTheChosenActionsIsTheReinforceGradient) {
  const PolicyConfig config = tinyConfig(true);
  const map::CellGrid grid = map::parseTextMap("....\n.#..\n....\n..#.\n", "g").grid;
  Rng init(5);
  PolicyParams<double> params;
  params.initialize(config, init);
  CoverageEnv env(grid, {0, 15}, {3, 1}, config.envConfig(true));
  EpisodeRunner<double> runner(config);
  Rng rng(9);
  runner.play(params, env, Decoding::kSample, &rng, true);
  ASSERT_GT(runner.decisions(), 6);
  std::vector<std::vector<int>> taken, every;
  for (int t = 0; t < runner.decisions(); ++t) {
    taken.push_back({runner.actionOf(t)});
    every.emplace_back();
    for (int a = 0; a < runner.observation(t).actions(); ++a) every.back().push_back(a);
  }
  const std::vector<double> coef{0.7, -1.3};
  PolicyParams<double> reinforce, labelled, none;
  reinforce.resize(config);
  labelled.resize(config);
  none.resize(config);
  const double l0 = runner.gradient(params, coef, reinforce);
  EXPECT_NEAR(runner.labelGradient(params, taken, coef, labelled), l0, 1e-12);
  const std::span<const double> r = reinforce.values(), l = labelled.values();
  double largest = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_NEAR(l[i], r[i], 1e-12 * (1 + std::abs(r[i]))) << "parameter " << i;
    largest = std::max(largest, std::abs(r[i]));
  }
  EXPECT_GT(largest, 1e-3);

  EXPECT_NEAR(runner.labelGradient(params, every, coef, none), 0.0, 1e-12);
  for (const double v : none.values()) EXPECT_NEAR(v, 0.0, 1e-12);
  EXPECT_THROW(runner.labelGradient(params, std::span<const std::vector<int>>(every.data(), 1), coef, none),
               std::invalid_argument);
}

TEST(EpisodeRunner, GreedyDeploymentAlwaysReachesFullCoverage) {
  // An untrained policy is arbitrary; the forced expansion after a lazy round still ends it.
  PolicyConfig config = tinyConfig(true);
  const map::CellGrid grid = map::parseTextMap("......\n.#..#.\n......\n..#...\n", "g").grid;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng init(seed);
    PolicyParams<float> params;
    params.initialize(config, init);
    params.dec_v *= 0.0F;  // every action equally likely: lazy ties win nothing
    params.lstm_b.setConstant(static_cast<float>(seed) - 5.0F);
    CoverageEnv env(grid, {0, 23, 12}, {0, 1, 2}, config.envConfig(false));
    EpisodeRunner<float> runner(config);
    runner.play(params, env, Decoding::kGreedy, nullptr, false);
    EXPECT_TRUE(env.fullCoverage()) << "seed " << seed;
  }
}

TEST(EpisodeRunner, SameSeedSameEpisode) {
  const PolicyConfig config = tinyConfig(true);
  const map::CellGrid grid = map::parseTextMap(".....\n.#...\n.....\n", "g").grid;
  Rng init(1);
  PolicyParams<float> params;
  params.initialize(config, init);
  std::vector<std::vector<int>> runs;
  for (int k = 0; k < 2; ++k) {
    CoverageEnv env(grid, {0, 14}, {0, 2}, config.envConfig(true));
    EpisodeRunner<float> runner(config);
    Rng rng(42);
    runner.play(params, env, Decoding::kSample, &rng, false);
    runs.push_back(env.chosen(0));
    runs.back().insert(runs.back().end(), env.chosen(1).begin(), env.chosen(1).end());
  }
  EXPECT_EQ(runs[0], runs[1]);
}

// The exact saving (last block only on the decoder's rows) changes no decision and no gradient.
TEST(EpisodeRunner, RowsOnlyLastBlockGivesTheSameEpisodeAndGradient) {
  PolicyConfig fast = tinyConfig(true);
  PolicyConfig full = fast;
  full.rows_only_last_block = false;
  const map::CellGrid grid = map::parseTextMap("......\n.#..#.\n......\n..#...\n", "g").grid;
  Rng init(4);
  PolicyParams<double> params;
  params.initialize(fast, init);
  const std::vector<double> coef{0.5, -0.25, 1.0};
  std::vector<std::vector<int>> chosen;
  std::vector<PolicyParams<double>> grads(2);
  int k = 0;
  for (const PolicyConfig& c : {fast, full}) {
    CoverageEnv env(grid, {0, 23, 12}, {3, 1, 2}, c.envConfig(true));
    EpisodeRunner<double> runner(c);
    Rng rng(8);
    runner.play(params, env, Decoding::kSample, &rng, true);
    grads[static_cast<std::size_t>(k)].resize(c);
    runner.gradient(params, coef, grads[static_cast<std::size_t>(k)]);
    chosen.push_back(env.chosen(0));
    ++k;
  }
  EXPECT_EQ(chosen[0], chosen[1]);
  EXPECT_TRUE(grads[0].blocks[1].wq.isApprox(grads[1].blocks[1].wq, 1e-10));
  EXPECT_TRUE(grads[0].embed_w.isApprox(grads[1].embed_w, 1e-10));
}

// Threads split the products and softmax into tiles fixed by the shapes: the same probabilities
// and the same gradient, bit for bit, with 1 or 3 threads. 23x23 cells (530 nodes) with the
// default d = 64 make the attention products large enough to use the threads.
TEST(PolicyNet, ThreadsGiveTheSameDecisionAndGradientBitForBit) {
  const PolicyConfig config;
  const map::Terrain t = map::generateTerrain({23, 23, 2, 3});
  Rng init(6);
  PolicyParams<double> params;
  params.initialize(config, init);
  CoverageEnv env(t.grid, t.starts, {0, 1, 2}, config.envConfig(true));
  std::vector<int> c;
  for (int k = 0; k < 9; ++k) {  // a few rounds in, so occupancy is not trivial
    env.candidates(env.currentRobot(), c);
    env.step(c.empty() ? env.lazyNode() : c.back());
  }
  Observation<double> obs;
  observe(env, env.currentRobot(), config, obs);
  const RowVector<double> query = RowVector<double>::Constant(config.d, 0.3);
  std::vector<std::vector<double>> probs, flat;
  for (const int threads : {1, 3}) {
    PolicyNet<double> net(config);
    net.setThreads(threads);
    EXPECT_EQ(net.threads(), threads);
    net.forward(params, obs, query);
    probs.emplace_back(net.probs().data(), net.probs().data() + net.actions());
    Vector<double> dlogits = Vector<double>::LinSpaced(net.actions(), -1.0, 1.0);
    PolicyParams<double> grad;
    grad.resize(config);
    RowVector<double> dquery = RowVector<double>::Zero(config.d);
    net.backward(params, obs, query, dlogits, grad, dquery);
    flat.emplace_back(dquery.data(), dquery.data() + dquery.size());
    grad.forEachTensor([&](const std::string&, const double* data, std::size_t n, const std::vector<int>&) {
      flat.back().insert(flat.back().end(), data, data + n);
    });
  }
  EXPECT_EQ(probs[0], probs[1]);
  EXPECT_EQ(flat[0], flat[1]);
}

TEST(PolicyNet, RefusesFewerThanOneThread) {
  PolicyNet<float> net{PolicyConfig{}};
  EXPECT_THROW(net.setThreads(0), std::invalid_argument);
}

}  // namespace
}  // namespace dodge::policy
