#pragma once
// The table-reproduction suite behind `dodge bench`: the paper's experiments (section VI) on
// seeded outdoor terrains, the same terrains for every planner.
//   table1     Table I: 49x49 cells (98x98 mini-cells), 8, 14 and 20 robots, random starts.
//   extension  Fig. 4: 40x40 cells, 12, 16 and 20 robots.
//   ablation   Fig. 3: 20x20 cells, 4 robots, the four trained variants (full, APF only, HG only,
//              neither), each evaluated greedily with the switches its policy file carries and
//              without the overlap trim, so that the policies themselves are compared.
// Run r of a team of m robots plays terrain "ROWSxCOLS:(first_seed + r)" with m robots, exactly
// what `dodge plan --terrain ROWSxCOLS:SEED --robots m --seed SEED` plans, so any row can be
// replayed alone. Runs spread over worker threads; every result but the measured plan time is
// the same whatever the number of threads.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dodge/plan/metrics.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/plan/post_pass.hpp"
#include "dodge/plan/registry.hpp"

namespace dodge::bench {

// One column of a comparison: a planner, or for the ablation a dodge policy file.
struct Entry {
  std::string label;           // name in tables and charts
  std::string planner;         // a planners::registry() name
  plan::OptionValues options;  // what the planner reads (dodge: policy, keep-overlap, no-balance)
  // A stage of another entry's plan: not planned itself, its rows are entry `source`'s subareas
  // after `pass` (plan::runPostPass). -1: planned.
  int source = -1;
  plan::PostPass pass{};
};

// Each dodge entry whose post-passes are on becomes its stages, all from one play of the policy:
// LABEL:chosen (the policy's subareas, neither trimmed nor balanced), LABEL:trimmed (only when
// both passes are on) and LABEL itself, what `dodge plan` with the same options gives. So the
// policy's own numbers always stand beside the post-passed ones.
std::vector<Entry> withStages(const std::vector<Entry>& entries);

// An ablation column: the dodge policy in `policy_file`, compared as trained (neither trimmed nor
// balanced).
Entry ablationVariant(std::string label, const std::filesystem::path& policy_file);

struct SuiteSpec {
  std::string name;  // table1, extension, ablation
  int rows = 0;
  int cols = 0;
  std::vector<int> robots;  // team sizes, in table order
  int runs = 0;             // terrains per team size
  std::uint64_t first_seed = 1;
  std::vector<Entry> entries;
  int threads = 1;
  bool team_reward = false;  // ablation: also play each dodge entry to the training horizon
};

// The experiment's defaults: its map size, team sizes, run count and planners (or, for the
// ablation, the variant policies under `configs/policy/ablation/`). Throws dodge::UsageError for
// an unknown name.
SuiteSpec defaultSpec(const std::string& name);

struct RunResult {
  int entry = 0;  // index into SuiteSpec::entries
  int robots = 0;
  std::uint64_t seed = 0;
  plan::Metrics metrics;                 // plan_seconds measured around plan()
  std::optional<double> team_reward;     // R_m of eq. (4) at the training horizon, greedy (ablation)
  // Cells the balance pass moves when the post-passes (trim, then balance) run on this row's
  // subareas: how far from balanced they are. Divided by metrics.coverable_cells in summaries.
  int balance_moves = 0;
};

struct Example {
  int entry = 0;
  int robots = 0;
  std::uint64_t seed = 0;
  plan::Partition partition;
};

struct SuiteResult {
  SuiteSpec spec;
  std::vector<RunResult> runs;    // ordered by team size, then entry, then seed
  std::vector<Example> examples;  // per entry: the first terrain of the first team size
};

// Called after each finished run with (finished, total); from worker threads, one at a time.
using Progress = std::function<void(int, int)>;

// Runs every (team size, entry, seed). Throws what a planner throws (the first error, after every
// worker has stopped), or dodge::UsageError for an invalid spec.
SuiteResult runSuite(const SuiteSpec& spec, const Progress& progress = {});

// Aggregate of one (entry, team size) row.
struct Summary {
  int entry = 0;
  int robots = 0;
  int runs = 0;
  double ideal_max = 0, max = 0, min = 0;  // means
  double ratio_mean = 0, ratio_worst = 0;
  double overlap_mean = 0, overlap_worst = 0;  // overlap rate, as fractions
  double balance_share_mean = 0;               // RunResult::balance_moves / coverable cells
  int full_coverage_runs = 0;
  double seconds_median = 0, seconds_p10 = 0, seconds_p90 = 0;
  std::optional<double> team_reward_mean;
};

std::vector<Summary> summarize(const SuiteResult& result);

// The published figures of the paper's Table I for a planner label and team size, when it has some.
struct PaperRow {
  double ideal_max, max, min, ratio;
  const char* overlap;  // as printed ("-" or "< 4.66%")
};
std::optional<PaperRow> paperTable1(const std::string& label, int robots);

// Writers: a Markdown report (tables, paper figures beside for table1), a CSV per run, a CSV per
// summary row, and SVG bar charts (ratio, overlap, plan time on a log axis; team reward for the
// ablation).
std::string markdownReport(const SuiteResult& result, const std::vector<Summary>& summary);
std::string runsCsv(const SuiteResult& result);
std::string summaryCsv(const SuiteResult& result, const std::vector<Summary>& summary);

enum class Measure { kRatio, kOverlap, kPlanSeconds, kTeamReward };
std::string barChartSvg(const SuiteResult& result, const std::vector<Summary>& summary, Measure measure);

// Fig. 3 itself: the EMA baseline (team reward) against episodes of several training runs, from
// their curve.csv files (dodge train's columns; episodes and baseline are read). Throws
// dodge::InputError naming the file and line of a missing file or a malformed row.
struct Curve {
  std::string label;
  std::string csv;
};
std::string learningCurvesSvg(const std::vector<Curve>& curves);

}  // namespace dodge::bench
