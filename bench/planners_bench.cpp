// Partition planners on the paper's Table I setting: 49x49 cells (98x98 mini-cells), 10%
// obstacles, 8, 14 and 20 robots. Reports the balance ratio beside the time so a speed-up
// that hurts quality shows.
#include <benchmark/benchmark.h>

#include "dodge/map/terrain.hpp"
#include "dodge/plan/balance.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/planners/registry.hpp"

namespace {

void runPlanner(benchmark::State& state, const char* name) {
  const int robots = static_cast<int>(state.range(0));
  const auto terrain = dodge::map::generateTerrain({49, 49, 7, robots});
  const auto planner = dodge::planners::registry().make(name);
  const dodge::plan::Problem problem{&terrain.grid, terrain.starts, 7};
  dodge::plan::Partition partition;
  for (auto _ : state) {
    partition = planner->plan(problem);
    benchmark::DoNotOptimize(partition.subareas.data());
  }
  const auto m = dodge::plan::computeMetrics(terrain.grid, partition);
  state.counters["ratio"] = m.ratio;
  state.counters["full"] = m.full_coverage ? 1 : 0;
}

void BM_Voronoi49(benchmark::State& state) { runPlanner(state, "voronoi"); }
void BM_Darp49(benchmark::State& state) { runPlanner(state, "darp"); }

// The post-pass the learned planner runs after its last round (trim, then balance), here on a
// baseline's plan: MFC's overlapping trees, or Voronoi's unbalanced regions, the hardest input
// (every cell of the imbalance moves). Timed on a fresh copy each iteration.
void runPostPass(benchmark::State& state, const char* name) {
  const int robots = static_cast<int>(state.range(0));
  const auto terrain = dodge::map::generateTerrain({49, 49, 7, robots});
  const dodge::plan::Partition input = dodge::planners::registry().make(name)->plan({&terrain.grid, terrain.starts, 7});
  dodge::plan::Partition partition;
  for (auto _ : state) {
    state.PauseTiming();
    partition = input;
    state.ResumeTiming();
    dodge::plan::runPostPass(terrain.grid, terrain.starts, partition, dodge::plan::PostPass{});
    benchmark::DoNotOptimize(partition.subareas.data());
  }
  const auto before = dodge::plan::computeMetrics(terrain.grid, input);
  const auto after = dodge::plan::computeMetrics(terrain.grid, partition);
  state.counters["ratio_in"] = before.ratio;
  state.counters["ratio"] = after.ratio;
  state.counters["overlap_in"] = before.overlap_cells;
  state.counters["overlap"] = after.overlap_cells;
}

void BM_PostPassMfc49(benchmark::State& state) { runPostPass(state, "mfc"); }
void BM_PostPassVoronoi49(benchmark::State& state) { runPostPass(state, "voronoi"); }

BENCHMARK(BM_Voronoi49)->Arg(8)->Arg(14)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Darp49)->Arg(8)->Arg(14)->Arg(20)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_PostPassMfc49)->Arg(8)->Arg(14)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PostPassVoronoi49)->Arg(8)->Arg(14)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
