#include "dodge/bench/suite.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>
#include <utility>

#include "dodge/core/error.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/balance.hpp"
#include "dodge/plan/darp_planner.hpp"
#include "dodge/policy/environment.hpp"
#include "dodge/policy/episode.hpp"
#include "dodge/planners/registry.hpp"
#include "dodge/policy/policy_file.hpp"

namespace dodge::bench {
namespace {

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[i];
}

std::filesystem::path policyPath(const Entry& e) {
  const std::string file = e.options.text("policy").value_or("");
  return file.empty() ? policy::defaultPolicyPath() : std::filesystem::path(file);
}

// One planning job: team size index, entry, run.
struct Job {
  std::size_t team = 0;
  int entry = 0;
  int run = 0;
};

void checkSpec(const SuiteSpec& spec) {
  if (spec.rows <= 0 || spec.cols <= 0) throw UsageError("bench: map size: expected at least 1x1 cells");
  if (spec.runs <= 0) throw UsageError("bench: runs: expected at least 1, found " + std::to_string(spec.runs));
  if (spec.entries.empty()) throw UsageError("bench: no planners to compare");
  if (spec.robots.empty()) throw UsageError("bench: no team sizes");
  if (spec.threads <= 0) throw UsageError("bench: threads: expected at least 1, found " + std::to_string(spec.threads));
  for (const Entry& e : spec.entries) {
    if (e.source >= static_cast<int>(spec.entries.size()) || (e.source >= 0 && spec.entries[static_cast<std::size_t>(e.source)].source >= 0)) {
      throw UsageError("bench: entry '" + e.label + "': its source is not a planned entry");
    }
  }
}

// Where the result of (team size index, entry, run) goes in SuiteResult::runs.
std::size_t slot(const SuiteSpec& spec, std::size_t team, int entry, int run) {
  return (team * spec.entries.size() + static_cast<std::size_t>(entry)) * static_cast<std::size_t>(spec.runs) +
         static_cast<std::size_t>(run);
}

// RunResult::balance_moves of `partition`: what the post-passes' balance moves on a copy.
int balanceMoves(const map::Terrain& terrain, const plan::Partition& partition) {
  plan::Partition copy = partition;
  return plan::runPostPass(terrain.grid, terrain.starts, copy, plan::PostPass{true, true}).moved;
}

// Team size outermost, then entry, then run: the order of SuiteResult::runs.
std::vector<Job> listJobs(const SuiteSpec& spec) {
  std::vector<Job> jobs;
  for (std::size_t t = 0; t < spec.robots.size(); ++t) {
    for (int e = 0; e < static_cast<int>(spec.entries.size()); ++e) {
      if (spec.entries[static_cast<std::size_t>(e)].source >= 0) continue;  // filled by its source's jobs
      for (int r = 0; r < spec.runs; ++r) jobs.push_back({t, e, r});
    }
  }
  return jobs;
}

// The order the workers take the jobs in. The learned planner's runs take far the longest: start
// them first so no thread is left with one at the end. The order changes timings only, never
// results.
std::vector<std::size_t> scheduleOrder(const SuiteSpec& spec, const std::vector<Job>& jobs) {
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), 0);
  auto cost = [&](std::size_t j) {
    return spec.entries[static_cast<std::size_t>(jobs[j].entry)].planner == "dodge" ? spec.robots[jobs[j].team] : -1;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  return order;
}

// R_m of the policy's greedy episode on the terrain, robots numbered from 0.
double teamReward(const map::Terrain& terrain, int robots, const policy::LoadedPolicy& p) {
  std::vector<int> ids(static_cast<std::size_t>(robots));
  std::iota(ids.begin(), ids.end(), 0);
  policy::CoverageEnv env(terrain.grid, terrain.starts, ids, p.config.envConfig(true));
  policy::EpisodeRunner<float> runner(p.config);
  runner.play(p.params, env, policy::Decoding::kGreedy, nullptr, false);
  return env.reward();
}

// What one worker thread builds once and reuses: planners and policies by entry.
struct WorkerCache {
  std::map<int, std::unique_ptr<plan::Planner>> planners;
  std::map<int, policy::LoadedPolicy> policies;
};

// One suite run: the jobs, their results, and what the worker threads share.
class SuiteRun {
 public:
  SuiteRun(const SuiteSpec& spec, const Progress& progress);

  // Runs every job on spec.threads threads (the caller's among them); rethrows the first error.
  SuiteResult run();

 private:
  // A worker: takes the next job until none is left or one failed.
  void work();
  // Plans one job into its entry's slot and its stages' slots; keeps the examples.
  void runJob(const Job& job, WorkerCache& cache);
  // One row's result from a finished partition.
  void record(const Job& job, int entry, const map::Terrain& terrain, const plan::Partition& partition, double seconds,
              std::optional<double> team_reward);

  const SuiteSpec& spec_;
  const Progress& progress_;
  const std::vector<Job> jobs_;
  const std::vector<std::size_t> order_;
  SuiteResult result_;
  std::vector<std::optional<plan::Partition>> example_of_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::mutex mutex_;
  int finished_ = 0;
};

SuiteRun::SuiteRun(const SuiteSpec& spec, const Progress& progress)
    : spec_(spec),
      progress_(progress),
      jobs_(listJobs(spec)),
      order_(scheduleOrder(spec, jobs_)),
      result_{spec, std::vector<RunResult>(spec.robots.size() * spec.entries.size() * static_cast<std::size_t>(spec.runs)), {}},
      example_of_(spec.entries.size()) {}

SuiteResult SuiteRun::run() {
  const int threads = std::min<int>(spec_.threads, static_cast<int>(jobs_.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([this] { work(); });
  work();
  for (auto& t : pool) t.join();
  if (error_) std::rethrow_exception(error_);
  for (std::size_t e = 0; e < spec_.entries.size(); ++e) {
    result_.examples.push_back({static_cast<int>(e), spec_.robots[0], spec_.first_seed, std::move(*example_of_[e])});
  }
  return std::move(result_);
}

void SuiteRun::work() {
  WorkerCache cache;
  try {
    for (std::size_t i = next_++; i < jobs_.size() && !failed_; i = next_++) {
      runJob(jobs_[order_[i]], cache);
      const std::lock_guard lock(mutex_);
      ++finished_;
      if (progress_) progress_(finished_, static_cast<int>(jobs_.size()));
    }
  } catch (...) {
    const std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
    failed_ = true;
  }
}

void SuiteRun::runJob(const Job& job, WorkerCache& cache) {
  const Entry& entry = spec_.entries[static_cast<std::size_t>(job.entry)];
  auto& planner = cache.planners[job.entry];
  if (!planner) planner = planners::registry().make(entry.planner, entry.options);
  const int robots = spec_.robots[job.team];
  const std::uint64_t seed = spec_.first_seed + static_cast<std::uint64_t>(job.run);
  const map::Terrain terrain = map::generateTerrain({spec_.rows, spec_.cols, seed, robots});
  const plan::Problem problem{&terrain.grid, terrain.starts, seed};
  const auto t0 = std::chrono::steady_clock::now();
  const plan::Partition partition = planner->plan(problem);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::optional<double> team_reward;
  if (spec_.team_reward && entry.planner == "dodge") {
    auto it = cache.policies.find(job.entry);
    if (it == cache.policies.end()) {
      it = cache.policies.emplace(job.entry, policy::loadPolicy(policyPath(entry))).first;
    }
    team_reward = teamReward(terrain, robots, it->second);
  }
  record(job, job.entry, terrain, partition, seconds, team_reward);
  for (int e = 0; e < static_cast<int>(spec_.entries.size()); ++e) {
    const Entry& stage = spec_.entries[static_cast<std::size_t>(e)];
    if (stage.source != job.entry) continue;
    plan::Partition passed = partition;
    const auto s0 = std::chrono::steady_clock::now();
    plan::runPostPass(terrain.grid, terrain.starts, passed, stage.pass);
    const double pass_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    record(job, e, terrain, passed, seconds + pass_seconds, team_reward);
  }
}

void SuiteRun::record(const Job& job, int entry, const map::Terrain& terrain, const plan::Partition& partition,
                      double seconds, std::optional<double> team_reward) {
  // Each slot belongs to one job, so workers write their own slots without a lock.
  RunResult& out = result_.runs[slot(spec_, job.team, entry, job.run)];
  out.entry = entry;
  out.robots = spec_.robots[job.team];
  out.seed = spec_.first_seed + static_cast<std::uint64_t>(job.run);
  out.metrics = plan::computeMetrics(terrain.grid, partition);
  out.metrics.plan_seconds = seconds;
  out.team_reward = team_reward;
  out.balance_moves = balanceMoves(terrain, partition);
  if (job.team == 0 && job.run == 0) {
    const std::lock_guard lock(mutex_);
    example_of_[static_cast<std::size_t>(entry)] = partition;
  }
}

// The paragraph under the title: the experiment, how to replay a run, the columns' meaning.
void writeIntro(std::ostream& md, const SuiteSpec& spec) {
  md << "# dodge bench " << spec.name << "\n\n"
     << spec.rows << "x" << spec.cols << " cells (" << 2 * spec.rows << "x" << 2 * spec.cols
     << " mini-cells), outdoor-like terrain with 10% obstacles, random starts; " << spec.runs
     << " runs per row on terrain seeds " << spec.first_seed << "-" << spec.first_seed + static_cast<std::uint64_t>(spec.runs) - 1
     << " (run `dodge plan --terrain " << spec.rows << "x" << spec.cols << ":SEED --robots M --planner P --seed SEED` to replay one). "
     << "Path lengths in mini-cells; ratio = max / ideal max; overlap rate = overlap / coverable cells; plan time in seconds "
     << "(median, 10th-90th percentile) with " << spec.threads << " worker thread" << (spec.threads == 1 ? "" : "s") << ".";
  const bool staged = std::any_of(spec.entries.begin(), spec.entries.end(), [](const Entry& e) { return e.source >= 0; });
  if (staged) {
    md << " From one play of the policy per terrain: DODGE:chosen is the policy's own subareas, neither trimmed nor balanced;"
          " DODGE:trimmed after the overlap trim (plan::trimOverlaps); DODGE after the post-passes its options name, what"
          " `dodge plan` gives. Balance moves: the cells the balance pass (plan::balanceSubareas, after the trim) moves on a"
          " row's subareas, as a share of the coverable cells.";
  }
  if (std::any_of(spec.entries.begin(), spec.entries.end(), [](const Entry& e) { return e.planner == "darp" && e.label.ends_with(":own"); })) {
    md << " darp:own is DARP's own assignment (`--darp-own`), planned by itself; darp, its default variant, balances the"
          " assignments its iteration meets and ends when one is as balanced as the map allows.";
  }
  if (!staged) {
    // Whether the learned planner's double claims were trimmed (every dodge entry alike here).
    const auto dodge = std::find_if(spec.entries.begin(), spec.entries.end(), [](const Entry& e) { return e.planner == "dodge"; });
    if (dodge != spec.entries.end()) {
      md << (dodge->options.has("keep-overlap") ? " DODGE cells claimed twice kept in every holder;" : " DODGE cells claimed twice trimmed (plan::trimOverlaps);")
         << (!dodge->options.has("no-balance") ? " subareas balanced (plan::balanceSubareas)." : " subareas as large as the policy made them.");
    }
  }
  md << "\n\n";
}

void writeTableHead(std::ostream& md, const SuiteSpec& spec) {
  if (spec.team_reward) {
    md << "| variant | APF | HG | robots | runs | team reward mean | ratio mean | ratio worst | overlap rate mean | full coverage | plan s median |\n"
       << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  } else {
    md << "| planner | robots | runs | ideal max | max | min | ratio mean | ratio worst | overlap rate mean | overlap rate worst | "
          "balance moves | full coverage | plan s median | plan s p10-p90 |\n"
       << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  }
}

// The ablation's switches (APF, HG), read once per variant from its policy file; "?" elsewhere.
std::vector<std::pair<std::string, std::string>> ablationSwitches(const SuiteSpec& spec) {
  std::vector<std::pair<std::string, std::string>> switches(spec.entries.size(), {"?", "?"});
  for (std::size_t i = 0; spec.team_reward && i < spec.entries.size(); ++i) {
    if (spec.entries[i].planner != "dodge") continue;
    const policy::PolicyConfig config = policy::loadPolicy(policyPath(spec.entries[i])).config;
    switches[i] = {config.use_apf ? "yes" : "no", config.use_hg ? "yes" : "no"};
  }
  return switches;
}

void writeSummaryRows(std::ostream& md, const SuiteSpec& spec, const std::vector<Summary>& summary) {
  const std::vector<std::pair<std::string, std::string>> switches = ablationSwitches(spec);
  for (const Summary& s : summary) {
    const Entry& e = spec.entries[static_cast<std::size_t>(s.entry)];
    if (spec.team_reward) {
      const auto& [apf, hg] = switches[static_cast<std::size_t>(s.entry)];
      md << "| " << e.label << " | " << apf << " | " << hg << " | " << s.robots << " | " << s.runs << " | "
         << (s.team_reward_mean ? format("%.3f", *s.team_reward_mean) : "") << " | " << format("%.4f", s.ratio_mean) << " | "
         << format("%.4f", s.ratio_worst) << " | " << format("%.3f%%", 100 * s.overlap_mean) << " | " << s.full_coverage_runs << "/"
         << s.runs << " | " << format("%.3f", s.seconds_median) << " |\n";
    } else {
      md << "| " << e.label << " | " << s.robots << " | " << s.runs << " | " << format("%.1f", s.ideal_max) << " | "
         << format("%.1f", s.max) << " | " << format("%.1f", s.min) << " | " << format("%.4f", s.ratio_mean) << " | "
         << format("%.4f", s.ratio_worst) << " | " << format("%.3f%%", 100 * s.overlap_mean) << " | "
         << format("%.3f%%", 100 * s.overlap_worst) << " | " << format("%.2f%%", 100 * s.balance_share_mean) << " | "
         << s.full_coverage_runs << "/" << s.runs << " | "
         << format("%.3f", s.seconds_median) << " | " << format("%.3f", s.seconds_p10) << "-" << format("%.3f", s.seconds_p90)
         << " |\n";
    }
  }
}

// For table1, the rows the paper's Table I has, beside its figures.
void writePaperComparison(std::ostream& md, const SuiteSpec& spec, const std::vector<Summary>& summary) {
  bool any_paper = false;
  for (const Summary& s : summary) any_paper = any_paper || paperTable1(spec.entries[static_cast<std::size_t>(s.entry)].planner, s.robots);
  if (spec.name != "table1" || !any_paper) return;
  md << "\nBeside the paper's Table I (98x98 mini-cells, 100 runs; its overlap column as printed):\n\n"
     << "| planner | robots | paper max | ours max | paper min | ours min | paper ratio | ours ratio | paper overlap | ours overlap |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Summary& s : summary) {
    const Entry& e = spec.entries[static_cast<std::size_t>(s.entry)];
    const auto paper = paperTable1(e.planner, s.robots);
    if (!paper) continue;
    md << "| " << e.label << " | " << s.robots << " | " << format("%.0f", paper->max) << " | " << format("%.1f", s.max) << " | "
       << format("%.0f", paper->min) << " | " << format("%.1f", s.min) << " | " << format("%.4g", paper->ratio) << " | "
       << format("%.4f", s.ratio_mean) << " | " << paper->overlap << " | " << format("%.3f%%", 100 * s.overlap_mean) << " |\n";
  }
}

}  // namespace

Entry ablationVariant(std::string label, const std::filesystem::path& policy_file) {
  Entry e{std::move(label), "dodge", {}};
  e.options.setText("policy", policy_file.string());
  e.options.setSwitch("keep-overlap");
  e.options.setSwitch("no-balance");
  return e;
}

std::vector<Entry> withStages(const std::vector<Entry>& entries) {
  std::vector<Entry> out;
  for (const Entry& e : entries) {
    if (e.planner == "darp" && e.source < 0 && !e.options.has("darp-own") &&
        plan::darpVariant(e.options.text("darp-variant").value_or("dodge"), "darp-variant").balance) {
      // DARP's own assignment (darp:own), planned by itself: the default variant balances what
      // its iteration meets on the way and may end before the iteration would.
      Entry own = e;
      own.label = e.label + ":own";
      own.options.setSwitch("darp-own");
      out.push_back(std::move(own));
      out.push_back(e);
      continue;
    }
    const plan::PostPass pass{!e.options.has("keep-overlap"), !e.options.has("no-balance")};
    if (e.planner != "dodge" || e.source >= 0 || (!pass.trim && !pass.balance)) {
      out.push_back(e);
      continue;
    }
    Entry chosen = e;
    chosen.label = e.label + ":chosen";
    chosen.options.setSwitch("keep-overlap");
    chosen.options.setSwitch("no-balance");
    const int source = static_cast<int>(out.size());
    out.push_back(std::move(chosen));
    if (pass.trim && pass.balance) out.push_back(Entry{e.label + ":trimmed", e.planner, e.options, source, plan::PostPass{true, false}});
    out.push_back(Entry{e.label, e.planner, e.options, source, pass});
  }
  return out;
}

SuiteSpec defaultSpec(const std::string& name) {
  const std::vector<Entry> planners{{"voronoi", "voronoi", {}}, {"darp", "darp", {}}, {"mfc", "mfc", {}},
                                    {"awstc", "awstc", {}},     {"dodge", "dodge", {}}};
  if (name == "table1") return SuiteSpec{name, 49, 49, {8, 14, 20}, 100, 1, planners, 1, false};
  if (name == "extension") return SuiteSpec{name, 40, 40, {12, 16, 20}, 20, 1, planners, 1, false};
  if (name == "ablation") {
    const std::filesystem::path dir = policy::defaultPolicyPath().parent_path() / "ablation";
    std::vector<Entry> variants;
    for (const char* v : {"full", "apf", "hg", "none"}) variants.push_back(ablationVariant(v, dir / (std::string(v) + ".policy")));
    return SuiteSpec{name, 20, 20, {4}, 20, 1, variants, 1, true};
  }
  throw UsageError("bench: expected table1, extension or ablation, found '" + name + "'");
}

SuiteResult runSuite(const SuiteSpec& spec, const Progress& progress) {
  checkSpec(spec);
  return SuiteRun(spec, progress).run();
}

std::vector<Summary> summarize(const SuiteResult& result) {
  std::vector<Summary> rows;
  const SuiteSpec& spec = result.spec;
  for (int robots : spec.robots) {
    for (int e = 0; e < static_cast<int>(spec.entries.size()); ++e) {
      Summary s;
      s.entry = e;
      s.robots = robots;
      std::vector<double> seconds;
      double reward = 0;
      int rewarded = 0;
      for (const RunResult& r : result.runs) {
        if (r.entry != e || r.robots != robots) continue;
        const plan::Metrics& m = r.metrics;
        ++s.runs;
        s.ideal_max += m.ideal_max;
        s.max += m.max;
        s.min += m.min;
        s.ratio_mean += m.ratio;
        s.ratio_worst = std::max(s.ratio_worst, m.ratio);
        s.overlap_mean += m.overlap_rate;
        s.overlap_worst = std::max(s.overlap_worst, m.overlap_rate);
        s.balance_share_mean += m.coverable_cells > 0 ? static_cast<double>(r.balance_moves) / m.coverable_cells : 0.0;
        s.full_coverage_runs += m.full_coverage ? 1 : 0;
        seconds.push_back(m.plan_seconds);
        if (r.team_reward) {
          reward += *r.team_reward;
          ++rewarded;
        }
      }
      if (s.runs == 0) continue;
      const double n = s.runs;
      s.ideal_max /= n;
      s.max /= n;
      s.min /= n;
      s.ratio_mean /= n;
      s.overlap_mean /= n;
      s.balance_share_mean /= n;
      s.seconds_median = quantile(seconds, 0.5);
      s.seconds_p10 = quantile(seconds, 0.1);
      s.seconds_p90 = quantile(seconds, 0.9);
      if (rewarded > 0) s.team_reward_mean = reward / rewarded;
      rows.push_back(s);
    }
  }
  return rows;
}

std::optional<PaperRow> paperTable1(const std::string& label, int robots) {
  struct Row {
    const char* label;
    int robots;
    PaperRow row;
  };
  // Table I of the paper: 98x98 mini-cells, 100 runs per row; path lengths in mini-cells.
  static const Row kRows[] = {
      {"darp", 8, {1079, 1082, 1078, 1.003, "-"}},      {"mfc", 8, {1079, 1247, 873, 1.16, "-"}},
      {"awstc", 8, {1032, 1080, 1076, 1.047, "< 4.66%"}}, {"dodge", 8, {1081, 1216, 880, 1.13, "< 0.02%"}},
      {"darp", 14, {616, 620, 616, 1.006, "-"}},        {"mfc", 14, {616, 746, 464, 1.21, "-"}},
      {"awstc", 14, {600, 644, 640, 1.073, "< 7.33%"}}, {"dodge", 14, {618, 684, 460, 1.11, "< 0.03%"}},
      {"darp", 20, {431, 434, 430, 1.007, "-"}},        {"mfc", 20, {431, 551, 296, 1.28, "-"}},
      {"awstc", 20, {420, 464, 460, 1.1045, "< 10.47%"}}, {"dodge", 20, {432, 496, 284, 1.15, "< 0.09%"}},
  };
  for (const Row& r : kRows) {
    if (label == r.label && robots == r.robots) return r.row;
  }
  return std::nullopt;
}

std::string markdownReport(const SuiteResult& result, const std::vector<Summary>& summary) {
  const SuiteSpec& spec = result.spec;
  std::ostringstream md;
  writeIntro(md, spec);
  writeTableHead(md, spec);
  writeSummaryRows(md, spec, summary);
  writePaperComparison(md, spec, summary);
  return md.str();
}

std::string runsCsv(const SuiteResult& result) {
  std::ostringstream csv;
  csv << "planner,rows,cols,robots,seed,ideal_max,max,min,ratio,overlap_cells,overlap_rate,uncovered_cells,full_coverage,plan_seconds,"
         "team_reward,balance_moves\n";
  for (const RunResult& r : result.runs) {
    const plan::Metrics& m = r.metrics;
    csv << result.spec.entries[static_cast<std::size_t>(r.entry)].label << ',' << result.spec.rows << ',' << result.spec.cols << ','
        << r.robots << ',' << r.seed << ',' << format("%.2f", m.ideal_max) << ',' << m.max << ',' << m.min << ','
        << format("%.6f", m.ratio) << ',' << m.overlap_cells << ',' << format("%.6f", m.overlap_rate) << ',' << m.uncovered_cells
        << ',' << (m.full_coverage ? 1 : 0) << ',' << format("%.4f", m.plan_seconds) << ','
        << (r.team_reward ? format("%.4f", *r.team_reward) : "") << ',' << r.balance_moves << '\n';
  }
  return csv.str();
}

std::string summaryCsv(const SuiteResult& result, const std::vector<Summary>& summary) {
  std::ostringstream csv;
  csv << "planner,robots,runs,ideal_max,max,min,ratio_mean,ratio_worst,overlap_rate_mean,overlap_rate_worst,full_coverage_runs,"
         "plan_seconds_median,plan_seconds_p10,plan_seconds_p90,team_reward_mean,balance_share_mean\n";
  for (const Summary& s : summary) {
    csv << result.spec.entries[static_cast<std::size_t>(s.entry)].label << ',' << s.robots << ',' << s.runs << ','
        << format("%.2f", s.ideal_max) << ',' << format("%.2f", s.max) << ',' << format("%.2f", s.min) << ','
        << format("%.6f", s.ratio_mean) << ',' << format("%.6f", s.ratio_worst) << ',' << format("%.6f", s.overlap_mean) << ','
        << format("%.6f", s.overlap_worst) << ',' << s.full_coverage_runs << ',' << format("%.4f", s.seconds_median) << ','
        << format("%.4f", s.seconds_p10) << ',' << format("%.4f", s.seconds_p90) << ','
        << (s.team_reward_mean ? format("%.4f", *s.team_reward_mean) : "") << ',' << format("%.6f", s.balance_share_mean) << '\n';
  }
  return csv.str();
}

}  // namespace dodge::bench
