// dodge plan: partition, STC routes, metrics table, and the files a user asked for.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "commands.hpp"
#include "dodge/core/exit_status.hpp"
#include "dodge/io/plan_json.hpp"
#include "dodge/io/plan_svg.hpp"
#include "dodge/plan/darp_planner.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/route/stc.hpp"
#include "dodge/route/waypoints.hpp"
#include "dodge/planners/registry.hpp"
#include "dodge/policy/dodge_planner.hpp"
#include "planner_options.hpp"
#include "scenario.hpp"

namespace dodge::cli::detail {
namespace {

// The command's own spelling of the planners' "threads" option: its default is every core here.
const std::set<std::string> kOwnOptions{"threads"};

std::string planHelp() {
  const plan::PlannerRegistry& registry = planners::registry();
  std::string known;
  std::string list;
  for (const auto& p : registry.planners()) {
    known += (known.empty() ? "" : "|") + p.name;
    list += helpHead(p.name) + p.summary + "\n";
  }
  return "usage: dodge plan [--map FILE | --terrain RxC:SEED --robots N] [--starts ...] [--planner " + known +
         "]\n"
         "                  [--threads T] [planner options]\n"
         "                  [--out plan.json] [--svg plan.svg] [--routes routes.csv]\n"
         "\n"
         "Partitions the free cells among the robots, builds each robot's Spanning Tree Coverage\n"
         "route and prints the metrics (paper, Table I). Exits 1 if coverage is incomplete.\n"
         "\n"
         "planners:\n" +
         list +
         "\n"
         "options:\n" +
         std::string(kScenarioHelp) +
         "  --planner NAME        " + known + " (default darp)\n"
         "  --threads T           threads per plan, for planners that use them (default: every\n"
         "                        core); the plan does not depend on it\n" +
         plannerOptionsHelp(kOwnOptions) +
         "  --out FILE            plan as JSON: metrics, subareas, routes\n"
         "  --svg FILE            picture of obstacles, subareas, starts and routes\n"
         "  --routes FILE         route waypoints in world coordinates as CSV\n"
         "  --paths DIR           each robot's route as DIR/path-ID.yaml, a nav_msgs/Path (poses with\n"
         "                        yaw along the path) and the tool width\n"
         "  --frame-id NAME       frame of those paths (default map)\n"
         "  --help                this text\n";
}

// The summary row as Markdown, so it pastes into a README as it is.
void printMetricsTable(std::ostream& out, const std::string& planner, const plan::Metrics& m) {
  char row[256];
  out << "| planner | robots | ideal max | max | min | ratio | overlap rate | full coverage | plan s |\n"
         "|---|---:|---:|---:|---:|---:|---:|:---:|---:|\n";
  std::snprintf(row, sizeof row, "| %s | %d | %.1f | %d | %d | %.4f | %.3f%% | %s | %.3f |\n", planner.c_str(), m.robots,
                m.ideal_max, m.max, m.min, m.ratio, 100.0 * m.overlap_rate, m.full_coverage ? "yes" : "NO",
                m.plan_seconds);
  out << row;
}

// The planner --planner names, built with its options from the command line; --threads
// defaults to every core here.
std::unique_ptr<plan::Planner> makePlanner(const Args& args) {
  const plan::PlannerInfo& info = planners::registry().at(args.valueOr("--planner", "darp"), "--planner");
  plan::OptionValues options = plannerOptionValues(args, info, kOwnOptions);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const long long threads = args.integer("--threads", 1, 1024, cores);
  if (info.option("threads") != nullptr) options.setInteger("threads", threads);
  return info.make(options);
}

// The learned planner's progress on stderr once a plan has run for 2 s: cells covered on the grid
// it plans on, elapsed time and ETA (its decisions cost about the same each, so the ETA is linear
// in the cells left); redrawn in place on a terminal, else a line every tenth of the way.
class PlanProgress {
 public:
  // `unit`: what the planner's grid is made of ("cells", "blocks").
  PlanProgress(std::ostream& err, std::string unit)
      : err_(err), unit_(std::move(unit)), tty_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}
  ~PlanProgress() {
    if (shown_ && tty_) err_ << '\n' << std::flush;
  }

  void operator()(int uncovered, int total) {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 2.0 || total <= 0) return;
    const int done = total - uncovered;
    const int tenth = done * 10 / total;
    if (tty_ ? now - last_ < std::chrono::milliseconds(250) : tenth == last_tenth_) return;
    last_ = now;
    last_tenth_ = tenth;
    shown_ = true;
    const double eta = done > 0 ? elapsed / done * uncovered : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "%splanning: %d/%d %s %3d%%  elapsed %s  ETA %s%s", tty_ ? "\r" : "", done, total,
                  unit_.c_str(), done * 100 / total, formatDuration(elapsed).c_str(), formatDuration(eta).c_str(), tty_ ? "" : "\n");
    err_ << line << std::flush;
  }

 private:
  std::ostream& err_;
  std::string unit_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
  int last_tenth_ = -1;
  bool shown_ = false;
};

// The timed partition, each robot's STC route and the metrics. The learned planner reports its
// progress on `err` and its block size in `block`.
io::PlanRecord planScenario(const Scenario& s, const plan::Planner& planner, const plan::Problem& problem, std::ostream& err,
                            int& block) {
  const auto t0 = std::chrono::steady_clock::now();
  io::PlanRecord record;
  if (const auto* learned = dynamic_cast<const policy::DodgePlanner*>(&planner)) {
    PlanProgress progress(err, learned->blockSize(problem) > 1 ? "blocks" : "cells");
    policy::DodgePlanner::Detail d = learned->planDetail(problem, [&](int uncovered, int total) { progress(uncovered, total); });
    const auto& h = d.horizon;
    const std::string unit = d.block > 1 ? " blocks" : " cells";
    err << "dodge plan: dodge: up to the training horizon of " << h.horizon << " rounds, " << h.claims << " claims ("
        << h.overlap_claims << " onto" << unit << " another robot held) and " << h.lazy_enclosed + h.lazy_free
        << " lazy choices (" << h.lazy_enclosed << " with no free candidate, " << h.lazy_free << " with one); "
        << h.uncovered << " free" << unit << " uncovered after it\n";
    record.partition = std::move(d.partition);
    block = d.block;
  } else if (const auto* darp = dynamic_cast<const plan::DarpPlanner*>(&planner)) {
    plan::DarpResult r = darp->solve(problem);
    record.partition = std::move(r.partition);
    if (r.budget_spent) {
      err << "dodge plan: darp: its budget of " << r.iteration_budget
          << " iterations ran out; the plan is the most balanced connected assignment it met, every subarea within "
          << r.threshold_cells << " cells of the fair share\n";
    }
    if (r.geodesic_fallback) {
      err << "dodge plan: darp: no assignment had every region connected after " << r.fallback_after
          << " iterations; the plan is the geodesic variant's\n";
    }
    if (r.balance_runs > 0) {
      err << "dodge plan: darp: " << r.iterations << " iterations, the balance pass on " << r.balance_runs
          << " of the assignments met" << (r.balance_at_target ? ", ended at what no plan can beat" : "")
          << "; the assignment balanced had a largest subarea of " << r.own_largest << " cells, the pass moved "
          << r.balance_moves << " (--darp-own: DARP's own)\n";
    }
  } else {
    record.partition = planner.plan(problem);
  }
  const auto t1 = std::chrono::steady_clock::now();
  record.planner = std::string(planner.name());
  record.map_source = s.source;
  record.grid = &s.grid;
  record.robot_ids = s.robot_ids;
  record.starts = s.starts;
  record.metrics = plan::computeMetrics(s.grid, record.partition);
  record.unreachable = s.unreachable;
  record.unreachable_regions = s.unreachable_regions;
  record.bound = plan::bottleneckBound(s.grid, s.starts);
  record.metrics.plan_seconds = std::chrono::duration<double>(t1 - t0).count();
  for (std::size_t k = 0; k < s.starts.size(); ++k) {
    record.routes.push_back({s.robot_ids[k], route::buildStcRoute(s.grid, record.partition.subareas[k].cells, s.starts[k])});
  }
  return record;
}

// The map, one line per robot and the metrics table; `block` is the learned planner's (0: none).
void printPlan(std::ostream& out, const Scenario& s, const io::PlanRecord& record, int block) {
  out << "map: " << s.source << ", " << s.grid.rows() << "x" << s.grid.cols() << " cells, " << s.grid.freeCount()
      << (s.unreachable.empty() ? " free" : " free and reachable (" + std::to_string(s.unreachable.size()) + " unreachable left out)")
      << "; planner " << record.planner
      << (block > 1 ? " on blocks of " + std::to_string(block) + "x" + std::to_string(block) + " cells"
                    : std::string(block == 1 ? " at cell level" : ""))
      << "; " << s.starts.size() << " robots\n\n";
  out << "robot  start       cells  route  turns\n";
  for (std::size_t k = 0; k < s.starts.size(); ++k) {
    const map::Cell c = s.grid.cell(s.starts[k]);
    char line[128];
    std::snprintf(line, sizeof line, "%-6d (%3d, %3d)  %5zu  %5zu  %5d\n", s.robot_ids[k], c.row, c.col,
                  record.partition.subareas[k].cells.size(), record.routes[k].route.waypoints.size(),
                  record.routes[k].route.turns);
    out << line;
  }
  out << '\n';
  printMetricsTable(out, record.planner, record.metrics);
}

// The free cells left out because no start reaches them: how many, their area and the largest
// regions, on stderr.
void reportUnreachable(std::ostream& err, const Scenario& s) {
  if (s.unreachable.empty()) return;
  const double cell_m = 2.0 * s.grid.geometry().resolution;
  char line[256];
  std::snprintf(line, sizeof line, "dodge plan: %zu free cells (%.1f m2) in %zu regions cannot be reached from any start and are left out",
                s.unreachable.size(), static_cast<double>(s.unreachable.size()) * cell_m * cell_m, s.unreachable_regions.size());
  err << line << " (--strict refuses such a map); the largest:";
  const std::size_t shown = std::min<std::size_t>(s.unreachable_regions.size(), 5);
  for (std::size_t k = 0; k < shown; ++k) {
    const map::FreeRegion& r = s.unreachable_regions[k];
    err << (k == 0 ? " " : ", ") << r.cells << " cells in rows " << r.first.row << "-" << r.last.row << ", cols " << r.first.col << "-"
        << r.last.col;
  }
  err << '\n';
}

// When a narrow passage, not the rounding, limits every plan: what and where, on stderr.
void reportBound(std::ostream& err, const Scenario& s, const io::PlanRecord& record) {
  const plan::BottleneckBound& b = record.bound;
  if (b.passage.empty()) return;
  std::string cells;
  for (const map::CellId id : b.passage) {
    const map::Cell c = s.grid.cell(id);
    cells += (cells.empty() ? "" : ", ") + ("(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")");
  }
  const int k = static_cast<int>(b.passage.size());
  char line[480];
  if (k == 1 && b.behind_starts == 0) {
    std::snprintf(line, sizeof line,
                  "dodge plan: %d free cells hang off the map through cell %s and hold no start, so one robot holds them "
                  "and that cell: no split into connected subareas without shared cells gets below %d cells or ratio %.4f here\n",
                  b.behind, cells.c_str(), b.cells, b.ratio());
  } else {
    std::snprintf(line, sizeof line,
                  "dodge plan: %d free cells with %d starts lie behind the %d-cell passage %s, so at most %d robots hold them "
                  "and the passage: no split into connected subareas without shared cells gets below %d cells or ratio %.4f here\n",
                  b.behind, b.behind_starts, k, cells.c_str(), b.behind_starts + k, b.cells, b.ratio());
  }
  err << line;
}

// The files --out, --svg and --routes ask for.
void writeRequestedFiles(std::ostream& out, const Args& args, const Scenario& s, const io::PlanRecord& record) {
  if (const auto path = args.value("--out")) {
    io::writeTextFile(*path, io::planToJson(record).dump(1) + "\n");
    out << "wrote " << *path << '\n';
  }
  if (const auto path = args.value("--svg")) {
    io::writeTextFile(*path, io::planToSvg(record));
    out << "wrote " << *path << '\n';
  }
  if (const auto dir = args.value("--paths")) {
    std::filesystem::create_directories(*dir);
    for (const auto& r : record.routes) {
      const std::filesystem::path file = std::filesystem::path(*dir) / ("path-" + std::to_string(r.robot_id) + ".yaml");
      route::writeNavPathFile(file, s.grid, r.route, args.valueOr("--frame-id", "map"));
    }
    out << "wrote " << record.routes.size() << " nav_msgs/Path files into " << *dir << '\n';
  }
  if (const auto path = args.value("--routes")) {
    std::ostringstream csv;
    route::writeRoutesCsv(csv, s.grid, record.routes);
    io::writeTextFile(*path, csv.str());
    out << "wrote " << *path << '\n';
  }
}

}  // namespace

int planCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  PlannerFlags flags = plannerFlags(kOwnOptions);
  flags.valued.insert({"--map", "--terrain", "--robots", "--starts", "--seed", "--planner", "--threads", "--out", "--svg", "--tool-width", "--robot-radius", "--start-poses", "--paths", "--frame-id",
                       "--routes"});
  flags.switches.insert({"--help", "--strict"});
  const Args args("dodge plan", argv, flags.valued, flags.switches);
  if (args.has("--help")) {
    out << planHelp();
    return 0;
  }
  const Scenario s = loadScenario(args);
  for (const std::string& w : s.warnings) err << "dodge plan: warning: " << w << '\n';
  reportUnreachable(err, s);
  const auto planner = makePlanner(args);
  const plan::Problem problem{&s.grid, s.starts, static_cast<std::uint64_t>(args.integer("--seed", 0, 1LL << 62, 1))};
  int block = 0;
  const io::PlanRecord record = planScenario(s, *planner, problem, err, block);
  reportBound(err, s, record);
  printPlan(out, s, record, block);
  writeRequestedFiles(out, args, s, record);
  return record.metrics.full_coverage ? exit_status::kOk : exit_status::kFailed;
}

}  // namespace dodge::cli::detail
