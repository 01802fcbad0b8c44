// The learned planner's cost: one decision of the policy at 101, 401 and 2402 nodes (10x10,
// 20x20 and 49x49 cells plus the lazy node), with the last encoder block on the decoder's rows
// only (rows=1, the default) and on every node (rows=0, the plain computation); forward alone
// and forward + backward (training); on 1 or 2 threads (PolicyNet::setThreads, same results);
// and a whole 20x20 plan. Weights are freshly initialised: the cost does not depend on their
// values.
#include <benchmark/benchmark.h>

#include "dodge/map/terrain.hpp"
#include "dodge/policy/episode.hpp"

namespace {

using dodge::policy::PolicyConfig;

struct Setup {
  dodge::map::Terrain terrain;
  PolicyConfig config;
  dodge::policy::PolicyParams<float> params;
  Setup(int side, int robots, bool rows_only) : terrain(dodge::map::generateTerrain({side, side, 3, robots})) {
    config.rows_only_last_block = rows_only;
    dodge::Rng rng(1);
    params.initialize(config, rng);
  }
};

int sideFor(int nodes) { return nodes == 101 ? 10 : nodes == 401 ? 20 : 49; }

void BM_Decision(benchmark::State& state) {
  const int nodes = static_cast<int>(state.range(0));
  const bool rows_only = state.range(1) != 0;
  const bool train = state.range(2) != 0;
  Setup s(sideFor(nodes), 8, rows_only);
  dodge::policy::CoverageEnv env(s.terrain.grid, s.terrain.starts, {0, 1, 2, 3, 4, 5, 6, 7}, s.config.envConfig(true));
  // A mid-episode state: two rounds played by lowest-index candidates.
  std::vector<int> c;
  for (int k = 0; k < 16; ++k) {
    env.candidates(env.currentRobot(), c);
    env.step(c.empty() ? env.lazyNode() : c.front());
  }
  dodge::policy::Observation<float> obs;
  dodge::policy::observe(env, env.currentRobot(), s.config, obs);
  dodge::policy::PolicyNet<float> net(s.config);
  net.setThreads(static_cast<int>(state.range(3)));
  dodge::policy::PolicyParams<float> grad;
  grad.resize(s.config);
  dodge::policy::RowVector<float> query = dodge::policy::RowVector<float>::Constant(s.config.d, 0.1F);
  dodge::policy::RowVector<float> dquery = dodge::policy::RowVector<float>::Zero(s.config.d);
  dodge::policy::Vector<float> dlogits = dodge::policy::Vector<float>::Constant(obs.actions(), 0.01F);
  for (auto _ : state) {
    net.forward(s.params, obs, query);
    if (train) net.backward(s.params, obs, query, dlogits, grad, dquery);
    benchmark::DoNotOptimize(net.probs().data());
  }
  state.counters["nodes"] = env.nodes();
  state.counters["decoder_rows"] = obs.used_rows;
}
BENCHMARK(BM_Decision)
    ->ArgNames({"nodes", "rows", "train", "threads"})
    ->Args({101, 1, 0, 1})->Args({101, 0, 0, 1})->Args({101, 1, 1, 1})->Args({101, 0, 1, 1})
    ->Args({401, 1, 0, 1})->Args({401, 0, 0, 1})
    ->Args({2402, 1, 0, 1})->Args({2402, 0, 0, 1})
    ->Args({101, 1, 0, 2})->Args({401, 1, 0, 2})->Args({2402, 1, 0, 2})->Args({2402, 0, 0, 2})
    ->Unit(benchmark::kMillisecond);

void BM_WholePlan20x20(benchmark::State& state) {
  Setup s(20, 4, state.range(0) != 0);
  int decisions = 0;
  for (auto _ : state) {
    dodge::policy::CoverageEnv env(s.terrain.grid, s.terrain.starts, {0, 1, 2, 3}, s.config.envConfig(false));
    dodge::policy::EpisodeRunner<float> runner(s.config);
    runner.net().setThreads(static_cast<int>(state.range(1)));
    runner.play(s.params, env, dodge::policy::Decoding::kGreedy, nullptr, false);
    decisions = runner.decisions();
  }
  state.counters["decisions"] = decisions;
}
BENCHMARK(BM_WholePlan20x20)
    ->ArgNames({"rows", "threads"})
    ->Args({1, 1})->Args({0, 1})->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace
