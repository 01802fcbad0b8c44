// dodge bench: the paper's experiments on seeded terrains, every planner on the same ones, with
// tables, CSV, charts and one example partition per planner.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <ostream>
#include <set>
#include <thread>
#include <unistd.h>

#include "commands.hpp"
#include "planner_options.hpp"
#include "dodge/bench/suite.hpp"
#include "dodge/core/args.hpp"
#include "dodge/core/error.hpp"
#include "dodge/core/exit_status.hpp"
#include "dodge/io/plan_json.hpp"
#include "dodge/io/plan_svg.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/planners/registry.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::cli::detail {
namespace {

// --threads here is the number of plans run at once; each plan runs on one thread.
const std::set<std::string> kOwnOptions{"threads"};

std::string plannerList() {
  std::string out;
  for (const auto& n : planners::registry().names()) out += (out.empty() ? "" : ",") + n;
  return out;
}

std::string benchHelp() {
  return "usage: dodge bench table1|extension|ablation [--runs N] [--planners LIST] [--threads T] [--out DIR]\n"
         "                  [--first-seed S] [--size RxC] [--robots LIST] [--policy FILE] [--variants LIST]\n"
         "                  [planner options]\n"
         "\n"
         "Reproduces the paper's experiments on seeded outdoor terrains (10% obstacles, random\n"
         "starts), the same terrains for every planner:\n"
         "  table1     Table I: 49x49 cells (98x98 mini-cells), 8, 14, 20 robots, 100 runs\n"
         "  extension  Fig. 4: 40x40 cells, 12, 16, 20 robots, 20 runs\n"
         "  ablation   Fig. 3: 20x20 cells, 4 robots, 20 runs, the trained variants full, apf,\n"
         "             hg, none (configs/policy/ablation/VARIANT.policy), compared as trained:\n"
         "             their subareas are neither trimmed nor balanced\n"
         "Prints a Markdown table and writes into DIR: report.md, runs.csv (one row per run),\n"
         "summary.csv, ratio.svg, overlap.svg, plan-time.svg and example-PLANNER.svg; for the\n"
         "ablation also team-reward.svg and, when each policy has its learning curve beside it\n"
         "(VARIANT.curve.csv, or curve.csv in its training folder), learning-curves.svg.\n"
         "Exits 1 if some run left a cell uncovered.\n"
         "\n"
         "options:\n"
         "  --runs N              terrains per team size (seeds S..S+N-1)\n"
         "  --planners LIST       comma-separated, of " + plannerList() + " (default all)\n"
         "  --threads T           worker threads (default: every core); results do not depend on it\n"
         "  --out DIR             output folder (default out/bench/NAME)\n"
         "  --first-seed S        first terrain seed (default 1)\n"
         "  --size RxC            map size in cells instead of the experiment's\n"
         "  --robots LIST         team sizes instead of the experiment's, e.g. 8,14,20\n"
         "  --variants LIST       ablation: LABEL=FILE,... policies to compare instead of the defaults\n"
         + plannerOptionsHelp(kOwnOptions) +
         "  --help                this text\n";
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::size_t from = 0;
  while (from <= text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    items.push_back(text.substr(from, comma - from));
    from = comma + 1;
  }
  return items;
}

bool isLabel(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  }
  return true;
}

// A bar redrawn in place on a terminal; elsewhere a line every tenth of the way.
class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& err) : err_(err), tty_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

  void operator()(int done, int total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int tenth = done * 10 / total;
    if (!tty_ && tenth == last_tenth_ && done != total) return;
    last_tenth_ = tenth;
    const int width = 30, filled = done * width / total;
    const double eta = done > 0 ? elapsed / done * (total - done) : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "%s[%s%s] %d/%d runs %3d%%  elapsed %s  ETA %s%s", tty_ ? "\r" : "",
                  std::string(static_cast<std::size_t>(filled), '#').c_str(),
                  std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total, done * 100 / total,
                  formatDuration(elapsed).c_str(), formatDuration(eta).c_str(), tty_ && done != total ? "" : "\n");
    err_ << line << std::flush;
  }

 private:
  std::ostream& err_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  int last_tenth_ = -1;
};

// A variant's learning curve: VARIANT.curve.csv beside VARIANT.policy, or the curve.csv of the
// training folder a policy.bin was exported into.
std::optional<std::filesystem::path> curveOf(const std::filesystem::path& policy) {
  for (const auto& csv : {std::filesystem::path(policy).replace_extension(".curve.csv"), policy.parent_path() / "curve.csv"}) {
    if (std::filesystem::exists(csv)) return csv;
  }
  return std::nullopt;
}

void writeExample(const bench::SuiteResult& result, const bench::Example& ex, const std::filesystem::path& path) {
  const bench::SuiteSpec& spec = result.spec;
  const map::Terrain terrain = map::generateTerrain({spec.rows, spec.cols, ex.seed, ex.robots});
  io::PlanRecord record;
  record.planner = spec.entries[static_cast<std::size_t>(ex.entry)].label;
  record.map_source = "terrain " + std::to_string(spec.rows) + "x" + std::to_string(spec.cols) + ":" + std::to_string(ex.seed);
  record.grid = &terrain.grid;
  record.starts = terrain.starts;
  record.partition = ex.partition;
  record.metrics = plan::computeMetrics(terrain.grid, record.partition);
  for (std::size_t k = 0; k < terrain.starts.size(); ++k) {
    record.robot_ids.push_back(static_cast<int>(k));
    record.routes.push_back({static_cast<int>(k), route::buildStcRoute(terrain.grid, record.partition.subareas[k].cells, terrain.starts[k])});
  }
  io::writeTextFile(path, io::planToSvg(record));
}

// --robots LIST: team sizes >= 1.
std::vector<int> parseTeamSizes(const std::string& list) {
  std::vector<int> robots;
  for (const std::string& item : splitList(list)) {
    int m = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), m);
    if (ec != std::errc() || end != item.data() + item.size() || m < 1) {
      throw UsageError("--robots: expected a comma-separated list of team sizes >= 1, found '" + list + "'");
    }
    robots.push_back(m);
  }
  return robots;
}

// The ablation's variants: --variants LABEL=FILE,... or the defaults, each policy file present.
void setAblationEntries(bench::SuiteSpec& spec, const Args& args) {
  if (args.has("--planners")) throw UsageError("--planners: the ablation compares policies; use --variants LABEL=FILE,...");
  if (const auto list = args.value("--variants")) {
    spec.entries.clear();
    for (const std::string& item : splitList(*list)) {
      const auto eq = item.find('=');
      if (eq == std::string::npos || !isLabel(item.substr(0, eq)) || eq + 1 == item.size()) {
        throw UsageError("--variants: expected LABEL=FILE with LABEL of letters, digits, '-' or '_', found '" + item + "'");
      }
      spec.entries.push_back(bench::ablationVariant(item.substr(0, eq), item.substr(eq + 1)));
    }
  }
  for (const bench::Entry& e : spec.entries) {
    const std::string policy = e.options.text("policy").value_or("");
    if (!std::filesystem::exists(policy)) {
      throw InputError(policy + ": ablation variant '" + e.label + "': no such policy file\n"
                       "hint: train the variants (configs/policy/README.md, \"Ablation\") or pass --variants LABEL=FILE,...");
    }
  }
}

// The planners of --planners LIST or the defaults, each with its options from the command line.
void setPlannerEntries(bench::SuiteSpec& spec, const Args& args) {
  if (args.has("--variants")) throw UsageError("--variants: only the ablation takes variants");
  if (const auto list = args.value("--planners")) {
    spec.entries.clear();
    for (const std::string& item : splitList(*list)) spec.entries.push_back({item, planners::registry().at(item, "--planners").name, {}});
  }
  for (bench::Entry& e : spec.entries) e.options = plannerOptionValues(args, planners::registry().at(e.planner, "--planners"), kOwnOptions);
  spec.entries = bench::withStages(spec.entries);
}

// The experiment `name` as the command line changes it.
bench::SuiteSpec suiteSpec(const std::string& name, const Args& args) {
  bench::SuiteSpec spec = bench::defaultSpec(name);
  spec.runs = static_cast<int>(args.integer("--runs", 1, 100000, spec.runs));
  spec.first_seed = static_cast<std::uint64_t>(args.integer("--first-seed", 1, 1LL << 62, 1));
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  spec.threads = static_cast<int>(args.integer("--threads", 1, 1024, cores));
  if (const auto size = args.value("--size")) {
    const map::TerrainSpec t = map::parseTerrainSpec(*size + ":1", "--size");
    spec.rows = t.rows;
    spec.cols = t.cols;
  }
  if (const auto list = args.value("--robots")) spec.robots = parseTeamSizes(*list);
  if (name == "ablation") {
    setAblationEntries(spec, args);
  } else {
    setPlannerEntries(spec, args);
  }
  return spec;
}

// Everything but report.md into `dir`: the CSV files, the charts and one example per entry.
void writeFiles(const std::filesystem::path& dir, const bench::SuiteResult& result, const std::vector<bench::Summary>& summary) {
  const bench::SuiteSpec& spec = result.spec;
  io::writeTextFile(dir / "runs.csv", bench::runsCsv(result));
  io::writeTextFile(dir / "summary.csv", bench::summaryCsv(result, summary));
  io::writeTextFile(dir / "ratio.svg", bench::barChartSvg(result, summary, bench::Measure::kRatio));
  io::writeTextFile(dir / "overlap.svg", bench::barChartSvg(result, summary, bench::Measure::kOverlap));
  io::writeTextFile(dir / "plan-time.svg", bench::barChartSvg(result, summary, bench::Measure::kPlanSeconds));
  if (spec.team_reward) {
    io::writeTextFile(dir / "team-reward.svg", bench::barChartSvg(result, summary, bench::Measure::kTeamReward));
    std::vector<bench::Curve> curves;
    for (const bench::Entry& e : spec.entries) {
      if (const auto csv = curveOf(e.options.text("policy").value_or(""))) curves.push_back({e.label, csv->string()});
    }
    if (curves.size() == spec.entries.size()) io::writeTextFile(dir / "learning-curves.svg", bench::learningCurvesSvg(curves));
  }
  for (const bench::Example& ex : result.examples) {
    std::string file = spec.entries[static_cast<std::size_t>(ex.entry)].label;
    std::replace(file.begin(), file.end(), ':', '-');  // dodge:chosen -> example-dodge-chosen.svg
    writeExample(result, ex, dir / ("example-" + file + ".svg"));
  }
}

}  // namespace

int benchCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  if (!argv.empty() && (argv[0] == "--help" || argv[0] == "-h")) {
    out << benchHelp();
    return 0;
  }
  if (argv.empty() || argv[0].starts_with("--")) throw UsageError("bench: expected table1, extension or ablation first\n" + benchHelp());
  const std::string name = argv[0];
  PlannerFlags flags = plannerFlags(kOwnOptions);
  flags.valued.insert({"--runs", "--planners", "--threads", "--out", "--first-seed", "--size", "--robots", "--variants"});
  flags.switches.insert("--help");
  const Args args("dodge bench " + name, std::vector<std::string>(argv.begin() + 1, argv.end()), flags.valued, flags.switches);
  if (args.has("--help")) {
    out << benchHelp();
    return 0;
  }
  const bench::SuiteSpec spec = suiteSpec(name, args);
  const std::filesystem::path dir = args.valueOr("--out", "out/bench/" + name);
  std::filesystem::create_directories(dir);

  err << "dodge bench " << name << ": " << spec.rows << "x" << spec.cols << " cells, robots";
  for (int m : spec.robots) err << ' ' << m;
  err << ", " << spec.entries.size() << (name == "ablation" ? " variants" : " planners") << ", " << spec.runs << " runs each, "
      << spec.threads << " threads\n";
  ProgressBar bar(err);
  const bench::SuiteResult result = bench::runSuite(spec, [&](int done, int total) { bar(done, total); });
  const std::vector<bench::Summary> summary = bench::summarize(result);

  const std::string report = bench::markdownReport(result, summary);
  io::writeTextFile(dir / "report.md", report);
  writeFiles(dir, result, summary);
  out << report << "\nwrote " << (dir / "report.md").string() << ", runs.csv, summary.csv and charts\n";

  int incomplete = 0;
  for (const bench::RunResult& r : result.runs) incomplete += r.metrics.full_coverage ? 0 : 1;
  if (incomplete > 0) {
    err << "dodge bench: " << incomplete << " runs left cells uncovered (see runs.csv, full_coverage = 0)\n";
    return exit_status::kFailed;
  }
  return exit_status::kOk;
}

}  // namespace dodge::cli::detail
