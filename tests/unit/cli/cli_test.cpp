// Drives `dodge` in-process, as a user would from the shell.
#include "dodge/cli/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dodge/map/cell_graph.hpp"
#include "dodge/map/default_map.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/planners/registry.hpp"
#include "temp_dir.hpp"

namespace dodge::cli {
namespace {

struct Result {
  int status;
  std::string out;
  std::string err;
};

Result dodge(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int status = run(args, out, err);
  return {status, out.str(), err.str()};
}

using testing_support::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Cli, DefaultMapIsValidAndConnected) {
  const map::LoadedMap m = map::parseTextMap(map::defaultMapText(), map::kDefaultMapName);
  EXPECT_EQ(m.starts.size(), 4U);
  EXPECT_TRUE(map::CellGraph(m.grid).freeSpaceConnected());
}

TEST(Cli, PlanOnTheDefaultMapPrintsTheTableAndWritesFiles) {
  TempDir dir;
  const Result r = dodge({"plan", "--planner", "voronoi", "--out", dir.file("plan.json"), "--svg", dir.file("plan.svg"),
                          "--routes", dir.file("routes.csv")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| planner | robots | ideal max | max | min | ratio | overlap rate | full coverage | plan s |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| voronoi | 4 |"), std::string::npos) << r.out;

  const auto plan = nlohmann::json::parse(slurp(dir.file("plan.json")));
  for (const char* key : {"ideal_max", "max", "min", "ratio", "overlap_rate", "full_coverage", "plan_seconds"}) {
    EXPECT_TRUE(plan["metrics"].contains(key)) << key;
  }
  EXPECT_TRUE(plan["metrics"]["full_coverage"].get<bool>());
  ASSERT_EQ(plan["subareas"].size(), 4U);
  ASSERT_EQ(plan["routes"].size(), 4U);
  std::size_t cells = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    cells += plan["subareas"][k]["cells"].size();
    EXPECT_EQ(plan["routes"][k]["waypoints"].size(), 4 * plan["subareas"][k]["cells"].size());
  }
  EXPECT_EQ(static_cast<int>(cells), plan["metrics"]["coverable_cells"].get<int>());

  const std::string svg = slurp(dir.file("plan.svg"));
  EXPECT_EQ(svg.rfind("<svg", 0), 0U);
  EXPECT_NE(svg.find("<polygon"), std::string::npos);
  EXPECT_EQ(slurp(dir.file("routes.csv")).rfind("robot,seq,mini_row,mini_col,x,y\n", 0), 0U);
}

TEST(Cli, PlanOnAGeneratedTerrainWithDarp) {
  const Result r = dodge({"plan", "--terrain", "20x20:3", "--robots", "5", "--planner", "darp"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| darp | 5 |"), std::string::npos) << r.out;
}

// The three variants plan; the reference's and this project's earlier DARP are there to compare.
TEST(Cli, DarpVariantsPlanAndAnUnknownOneIsNamed) {
  for (const char* v : {"dodge", "reference", "geodesic"}) {
    const Result r = dodge({"plan", "--terrain", "20x20:3", "--robots", "5", "--planner", "darp", "--darp-variant", v});
    ASSERT_EQ(r.status, 0) << v << ": " << r.err;
    EXPECT_NE(r.out.find("| darp | 5 |"), std::string::npos) << r.out;
  }
  const Result bad = dodge({"plan", "--terrain", "20x20:3", "--robots", "5", "--planner", "darp", "--darp-variant", "java"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("darp-variant: expected one of dodge, reference, geodesic, found 'java'"), std::string::npos) << bad.err;
}

// The committed policy (configs/policy/dodge.policy) loads, passes its test vectors and plans.
TEST(Cli, TheShippedPolicyPlansWithFullCoverage) {
  const Result r = dodge({"plan", "--terrain", "10x10:4", "--robots", "3", "--planner", "dodge", "--policy",
                          std::string(DODGE_CONFIGS_DIR) + "/policy/dodge.policy"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| dodge | 3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| yes |"), std::string::npos) << r.out;
}

// The overlap rate (percent) of `dodge plan`'s summary row for `planner`.
// Column `column` (0: planner) of the metrics row that `dodge plan` prints.
double metric(const std::string& out, const std::string& planner, int column) {
  const std::size_t row = out.find("| " + planner + " |");
  if (row == std::string::npos) return -1.0;
  std::size_t at = row;
  for (int bar = 0; bar < column; ++bar) at = out.find('|', at + 1);
  return std::stod(out.substr(at + 1));
}
double ratio(const std::string& out, const std::string& planner) { return metric(out, planner, 5); }
double overlapRate(const std::string& out, const std::string& planner) { return metric(out, planner, 6); }

// The format 1 policy claims cells twice on this terrain (the shipped one does not); by default
// they are trimmed.
TEST(Cli, DodgeTrimsDoubleClaimsUnlessAskedToKeepThem) {
  const std::vector<std::string> base{"plan",     "--terrain", "20x20:1", "--robots", "8", "--planner", "dodge",
                                      "--policy", std::string(DODGE_CONFIGS_DIR) + "/policy/v1/dodge.policy"};
  const Result trimmed = dodge(base);
  std::vector<std::string> keep = base;
  keep.push_back("--keep-overlap");
  const Result kept = dodge(keep);
  ASSERT_EQ(trimmed.status, 0) << trimmed.err;
  ASSERT_EQ(kept.status, 0) << kept.err;
  EXPECT_LT(overlapRate(trimmed.out, "dodge"), overlapRate(kept.out, "dodge")) << trimmed.out << kept.out;
  EXPECT_GT(overlapRate(kept.out, "dodge"), 0.0) << kept.out;
}

// By default the subareas are balanced after the trim; --no-balance leaves the policy's sizes.
TEST(Cli, DodgeBalancesUnlessAskedNotTo) {
  // 20 robots: the policy alone leaves this terrain uneven (with 8 or 16 it is already even).
  const std::vector<std::string> base{"plan", "--terrain", "20x20:1", "--robots", "20", "--planner", "dodge"};
  const Result balanced = dodge(base);
  std::vector<std::string> no_balance = base;
  no_balance.push_back("--no-balance");
  const Result uneven = dodge(no_balance);
  ASSERT_EQ(balanced.status, 0) << balanced.err;
  ASSERT_EQ(uneven.status, 0) << uneven.err;
  EXPECT_LT(ratio(balanced.out, "dodge"), ratio(uneven.out, "dodge")) << balanced.out << uneven.out;
  EXPECT_GE(ratio(balanced.out, "dodge"), 1.0) << balanced.out;
}

// Threads per decision change the speed, not the plan.
TEST(Cli, DodgePlansTheSameOnAnyThreadCount) {
  TempDir dir;
  std::vector<nlohmann::json> subareas;
  for (const char* threads : {"1", "2"}) {
    const std::string out = dir.file(std::string("plan-") + threads + ".json");
    const Result r = dodge({"plan", "--terrain", "20x20:2", "--robots", "6", "--planner", "dodge", "--threads", threads, "--out", out});
    ASSERT_EQ(r.status, 0) << r.err;
    subareas.push_back(nlohmann::json::parse(slurp(out))["subareas"]);
  }
  EXPECT_EQ(subareas[0], subareas[1]);
  const Result bad = dodge({"plan", "--terrain", "20x20:2", "--robots", "6", "--planner", "dodge", "--threads", "0"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos) << bad.err;
}

TEST(Cli, ExplicitStartsAreChecked) {
  const Result ok = dodge({"plan", "--terrain", "10x10:1", "--starts", "0,0;9,9", "--planner", "voronoi"});
  EXPECT_EQ(ok.status, 0) << ok.err;
  const Result off = dodge({"plan", "--terrain", "10x10:1", "--starts", "0,0;12,3"});
  EXPECT_EQ(off.status, 1);  // a start off the map is bad input, not a bad command line
  EXPECT_NE(off.err.find("--starts: robot 1"), std::string::npos) << off.err;
  EXPECT_NE(off.err.find("(12, 3)"), std::string::npos) << off.err;
  const Result bad = dodge({"plan", "--starts", "1;2"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--starts: '1': expected ROW,COL"), std::string::npos) << bad.err;
}

TEST(Cli, UsageErrorsNameTheOption) {
  const Result unknown = dodge({"plan", "--plannr", "darp"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown option '--plannr'"), std::string::npos) << unknown.err;
  const Result planner = dodge({"plan", "--planner", "magic"});
  EXPECT_EQ(planner.status, 2);
  EXPECT_NE(planner.err.find("--planner: expected one of voronoi, darp, mfc, awstc, dodge, found 'magic'"), std::string::npos) << planner.err;
  const Result robots = dodge({"plan", "--terrain", "10x10:1", "--robots", "many"});
  EXPECT_NE(robots.err.find("--robots: expected an integer in [1, 10000], found 'many'"), std::string::npos) << robots.err;
  const Result weight = dodge({"train", "--teacher", "balanced", "--teacher-weight", "heavy"});
  EXPECT_EQ(weight.status, 2);
  EXPECT_NE(weight.err.find("--teacher-weight: expected uniform or excess, found 'heavy'"), std::string::npos)
      << weight.err;
  const Result command = dodge({"plam"});
  EXPECT_EQ(command.status, 2);
  EXPECT_NE(command.err.find("unknown command 'plam'"), std::string::npos);
  const Result missing = dodge({"plan", "--map", "/nonexistent/dir/map.yaml"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/nonexistent/dir/map.yaml"), std::string::npos) << missing.err;
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* command : {"plan", "terrain", "bench", "mission", "train", "security"}) {
    const Result r = dodge({command, "--help"});
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.out.rfind("usage: dodge ", 0), 0U) << r.out;
  }
  EXPECT_EQ(dodge({"--help"}).status, 0);
}

// dodge security init writes a folder that check accepts, for a mission's robots or for N;
// dodge mission --security turns it on in a mission; mistakes are named.
TEST(Cli, SecurityInitWritesFilesThatCheckAndAMissionCanUse) {
  TempDir dir;
  const std::string out = dir.file("security");
  const std::string yard = std::string(DODGE_CONFIGS_DIR) + "/missions/yard-4.yaml";
  const Result init = dodge({"security", "init", "--mission", yard, "--out", out, "--days", "30"});
  ASSERT_EQ(init.status, 0) << init.err;
  EXPECT_NE(init.out.find("fleet CA, 4 robot identities and the monitor's, valid 30 days"), std::string::npos) << init.out;
  for (const char* identity : {"robot-0", "robot-3", "monitor"}) {
    const Result check = dodge({"security", "check", "--dir", out, "--identity", identity});
    EXPECT_EQ(check.status, 0) << check.err;
  }
  const Result stranger = dodge({"security", "check", "--dir", out, "--identity", "robot-4"});
  EXPECT_EQ(stranger.status, 1);
  EXPECT_NE(stranger.err.find(out + "/robot-4/cert.pem: expected a PEM certificate, found no file"), std::string::npos) << stranger.err;
  const Result again = dodge({"security", "init", "--robots", "2", "--out", out});
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("an existing CA is never overwritten"), std::string::npos) << again.err;
  const Result neither = dodge({"security", "init", "--out", dir.file("other")});
  EXPECT_EQ(neither.status, 2);
  EXPECT_NE(neither.err.find("expected one of --robots N, --mission FILE, found neither"), std::string::npos) << neither.err;
  EXPECT_EQ(dodge({"security", "sign"}).status, 2);

  const std::string mission = dir.file("secured.yaml");
  ASSERT_EQ(dodge({"mission", "--base", yard, "--security", out, "--out", mission}).status, 0);
  EXPECT_NE(slurp(mission).find("security: {dir: \"" + out + "\"}"), std::string::npos) << slurp(mission);
  const std::string open = dir.file("open.yaml");
  ASSERT_EQ(dodge({"mission", "--base", mission, "--no-security", "--out", open}).status, 0);
  EXPECT_EQ(slurp(open).find("security:"), std::string::npos) << slurp(open);
}

// The help texts come from the planner registry: every planner with its summary, every option
// under the planners that read it, and the commands accept exactly those options.
TEST(Cli, HelpListsEveryRegisteredPlannerAndItsOptions) {
  const std::string plan = dodge({"plan", "--help"}).out;
  const std::string bench = dodge({"bench", "--help"}).out;
  for (const auto& p : planners::registry().planners()) {
    EXPECT_NE(plan.find("  " + p.name), std::string::npos) << p.name;
    EXPECT_NE(plan.find(p.summary), std::string::npos) << p.name;
    EXPECT_NE(bench.find(p.name), std::string::npos) << p.name;
    for (const auto& o : p.options) {
      if (o.name == "threads") continue;  // each command spells its own --threads
      EXPECT_NE(plan.find("--" + o.name), std::string::npos) << o.name;
      EXPECT_NE(plan.find(p.name + ": " + o.help.front()), std::string::npos) << o.name;
      EXPECT_NE(bench.find("--" + o.name), std::string::npos) << o.name;
    }
  }
  // The learned planner's deployment-time changes are checked.
  const Result gamma = dodge({"plan", "--planner", "dodge", "--gamma", "1.5"});
  EXPECT_EQ(gamma.status, 2);
  EXPECT_NE(gamma.err.find("gamma: expected a number in [0, 1], found '1.5'"), std::string::npos) << gamma.err;
  const Result held = dodge({"plan", "--planner", "dodge", "--guide-held", "maybe"});
  EXPECT_EQ(held.status, 2);
  EXPECT_NE(held.err.find("guide-held: expected yes or no, found 'maybe'"), std::string::npos) << held.err;
  // An option no planner declares is an unknown option.
  EXPECT_EQ(dodge({"plan", "--planner", "voronoi", "--iterations", "5"}).status, 2);
}

// Free cells outside the walls and a closed room: planned is what the starts reach, the rest is
// reported (stderr, plan.json, the picture); --strict refuses the map as before.
TEST(Cli, FreeCellsNoStartReachesAreReportedAndLeftOut) {
  const TempDir dir;
  const std::string map = dir.write("site.txt",
                                    ".#######\n"
                                    ".#0...1#\n"
                                    ".#######\n"
                                    "..#..#..\n")
                              .string();
  const std::string json = (dir.path() / "plan.json").string();
  const std::string svg = (dir.path() / "plan.svg").string();
  const Result r = dodge({"plan", "--map", map, "--planner", "darp", "--out", json, "--svg", svg});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("9 free cells (9.0 m2) in 3 regions cannot be reached from any start and are left out"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the largest: 5 cells in rows 0-3, cols 0-1"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("5 free and reachable (9 unreachable left out)"), std::string::npos) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(plan["metrics"]["full_coverage"], true);
  EXPECT_EQ(plan["metrics"]["coverable_cells"], 5);
  EXPECT_EQ(plan["unreachable"]["cells"], 9);
  EXPECT_EQ(plan["metrics"]["unreachable_cells"], 9);
  EXPECT_DOUBLE_EQ(plan["metrics"]["unreachable_m2"].get<double>(), plan["unreachable"]["m2"].get<double>());
  EXPECT_EQ(plan["unreachable"]["regions"][0]["cells"], 5);
  EXPECT_NE(slurp(svg).find("9 free cells unreachable (orange)"), std::string::npos);
  const Result strict = dodge({"plan", "--map", map, "--planner", "darp", "--strict"});
  EXPECT_EQ(strict.status, 1) << strict.err;
  EXPECT_NE(strict.err.find("cannot be reached from any robot's start"), std::string::npos) << strict.err;
}

// --tool-width resamples the map: a 40x40-cell terrain of 0.5 m pixels with a 1 m tool is
// 20x20 cells of 2 m, and the plan's waypoints are 1 m apart.
TEST(Cli, ToolWidthResamplesTheMap) {
  const TempDir dir;
  const std::string map = (dir.path() / "site.yaml").string();
  ASSERT_EQ(dodge({"terrain", "--terrain", "40x40:7", "--robots", "4", "--out", map}).status, 0);
  const std::string json = (dir.path() / "plan.json").string();
  const Result r = dodge({"plan", "--map", map, "--robots", "4", "--planner", "darp", "--tool-width", "1", "--out", json});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(", 20x20 cells, "), std::string::npos) << r.out;
  const nlohmann::json plan = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(plan["map"]["resolution"], 1.0);
  EXPECT_EQ(plan["metrics"]["full_coverage"], true);
  const Result bad = dodge({"plan", "--map", map, "--robots", "4", "--tool-width", "0.2"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("tool width: expected at least the map's resolution, 0.5 m, found 0.2 m"), std::string::npos) << bad.err;
}

// Starts as world poses, as a mission's: the yard's cells are 1 m with the origin at the bottom
// left, so [1.5, 18.5] is cell (1, 1).
TEST(Cli, StartPosesAreTakenToTheirCells) {
  const Result r = dodge({"plan", "--planner", "voronoi", "--start-poses", "1.5,18.5;27.5,16.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(  1,   1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(  3,  27)"), std::string::npos) << r.out;
  const Result wall = dodge({"plan", "--planner", "voronoi", "--start-poses", "10.5,16.5"});
  EXPECT_EQ(wall.status, 2);
  EXPECT_NE(wall.err.find("--start-poses: robot 0: pose [10.5,16.5] is in cell (3, 10), an obstacle or unknown cell"), std::string::npos)
      << wall.err;
}

// dodge mission --tool-width writes the robot's size into the mission; the base's starts move to
// the cells holding their poses (the yard's 1 m cells become 2 m ones).
TEST(Cli, MissionWithAToolWidthMovesTheStarts) {
  const TempDir dir;
  const std::string out = (dir.path() / "m.yaml").string();
  const Result r = dodge({"mission", "--base", std::string(DODGE_CONFIGS_DIR) + "/missions/yard-4.yaml", "--tool-width", "1",
                          "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = slurp(out);
  EXPECT_NE(text.find("robot: {tool_width_m: 1}"), std::string::npos) << text;
  EXPECT_NE(text.find("- {id: 0, start: {cell: [0, 0]}}"), std::string::npos) << text;  // (1, 1) at 1 m
  EXPECT_NE(text.find("- {id: 3, start: {cell: [8, 11]}}"), std::string::npos) << text;  // (16, 23)
  const Result drawn = dodge({"mission", "--base", std::string(DODGE_CONFIGS_DIR) + "/missions/yard-4.yaml", "--tool-width", "1",
                              "--robot-radius", "0.5", "--robots", "3"});
  ASSERT_EQ(drawn.status, 0) << drawn.err;
  EXPECT_NE(drawn.out.find("robot: {tool_width_m: 1, radius_m: 0.5}"), std::string::npos) << drawn.out;
}

TEST(Cli, BenchWritesTheReportTablesAndCharts) {
  const TempDir dir;
  const Result r = dodge({"bench", "table1", "--runs", "2", "--size", "6x6", "--robots", "2,3", "--planners", "voronoi,mfc,dodge",
                          "--threads", "2", "--out", dir.path().string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| mfc | 3 | 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("12/12 runs 100%"), std::string::npos) << r.err;  // the progress line
  for (const char* file : {"report.md", "runs.csv", "summary.csv", "ratio.svg", "overlap.svg", "plan-time.svg", "example-voronoi.svg",
                           "example-mfc.svg", "example-dodge-chosen.svg", "example-dodge-trimmed.svg", "example-dodge.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / file)) << file;
  }
  const std::string runs = slurp((dir.path() / "runs.csv").string());
  // voronoi, mfc, and dodge's three stages (chosen, trimmed, trimmed and balanced).
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 1 + 5 * 2 * 2) << runs;
  EXPECT_NE(r.out.find("| dodge:chosen | 3 | 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| dodge:trimmed | 3 | 2 |"), std::string::npos) << r.out;
  EXPECT_EQ(slurp((dir.path() / "report.md").string()) + "\nwrote " + (dir.path() / "report.md").string() +
                ", runs.csv, summary.csv and charts\n",
            r.out);
}

// Runs.csv rows of `label` without the plan time (which differs between runs), keyed by robots
// and seed.
std::vector<std::string> rowsOf(const std::string& csv, const std::string& label) {
  std::vector<std::string> out;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(label + ",", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    cells.erase(cells.begin());      // the label
    cells.erase(cells.begin() + 12);  // plan_seconds
    std::string joined;
    for (const auto& c : cells) joined += c + ",";
    out.push_back(joined);
  }
  return out;
}

// The stages are the plans `dodge plan` gives with the matching switches, from one play.
// `dodge bench extension` with 2 runs per team size into dir/name; returns its runs.csv.
std::string benchRuns(const TempDir& dir, const std::string& name, const std::string& planner, const std::string& size,
                      const std::string& robots, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{"bench", "extension", "--runs", "2", "--size", size, "--robots", robots, "--planners", planner,
                                "--threads", "2", "--out", dir.file(name)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const Result r = dodge(argv);
  EXPECT_EQ(r.status, 0) << r.err;
  return slurp(dir.file(name) + "/runs.csv");
}

TEST(Cli, BenchDodgeStagesMatchThePlansWithThoseSwitches) {
  const TempDir dir;
  const auto bench = [&](const std::string& name, const std::vector<std::string>& extra) {
    return benchRuns(dir, name, "dodge", "8x8", "3,4", extra);
  };
  const std::string staged = bench("staged", {});
  const std::string chosen = bench("chosen", {"--keep-overlap", "--no-balance"});
  const std::string trimmed = bench("trimmed", {"--no-balance"});
  ASSERT_EQ(rowsOf(staged, "dodge:chosen").size(), 4U);
  EXPECT_EQ(rowsOf(staged, "dodge:chosen"), rowsOf(chosen, "dodge"));
  EXPECT_EQ(rowsOf(staged, "dodge:trimmed"), rowsOf(trimmed, "dodge"));
  EXPECT_EQ(rowsOf(trimmed, "dodge:chosen"), rowsOf(chosen, "dodge"));
  // Balanced rows need no more balancing.
  for (const std::string& row : rowsOf(staged, "dodge")) EXPECT_EQ(row.substr(row.rfind(',', row.size() - 2) + 1), "0,") << row;
}

// DARP's default adds the balance pass: the bench reports DARP's own assignment beside it
// (darp:own, what `--darp-own` gives), planned by itself.
TEST(Cli, BenchDarpOwnRowsAreTheAssignmentsOfDarpOwn) {
  const TempDir dir;
  const std::string staged = benchRuns(dir, "staged", "darp", "12x12", "6,9", {});
  const std::string own = benchRuns(dir, "own", "darp", "12x12", "6,9", {"--darp-own"});
  ASSERT_EQ(rowsOf(staged, "darp:own").size(), 4U);
  EXPECT_EQ(rowsOf(staged, "darp:own"), rowsOf(own, "darp"));
  EXPECT_TRUE(rowsOf(own, "darp:own").empty());
  ASSERT_EQ(rowsOf(staged, "darp").size(), 4U);
  for (const std::string& row : rowsOf(staged, "darp")) EXPECT_EQ(row.substr(row.rfind(',', row.size() - 2) + 1), "0,") << row;
}

TEST(Cli, BenchErrorsNameTheOption) {
  const Result name = dodge({"bench", "table2"});
  EXPECT_EQ(name.status, 2);
  EXPECT_NE(name.err.find("bench: expected table1, extension or ablation, found 'table2'"), std::string::npos) << name.err;
  const Result planner = dodge({"bench", "table1", "--planners", "darp,magic"});
  EXPECT_EQ(planner.status, 2);
  EXPECT_NE(planner.err.find("--planners: expected one of voronoi, darp, mfc, awstc, dodge, found 'magic'"), std::string::npos)
      << planner.err;
  const Result robots = dodge({"bench", "extension", "--robots", "8,x"});
  EXPECT_NE(robots.err.find("--robots: expected a comma-separated list of team sizes >= 1, found '8,x'"), std::string::npos)
      << robots.err;
  const Result variants = dodge({"bench", "ablation", "--variants", "full=/nonexistent/full.policy"});
  EXPECT_EQ(variants.status, 1);
  EXPECT_NE(variants.err.find("/nonexistent/full.policy: ablation variant 'full': no such policy file"), std::string::npos)
      << variants.err;
  const Result label = dodge({"bench", "ablation", "--variants", "a b=x.policy"});
  EXPECT_NE(label.err.find("--variants: expected LABEL=FILE"), std::string::npos) << label.err;
}

TEST(Cli, TerrainWritesARosMapThatLoadsBackIdentically) {
  TempDir dir;
  const Result r = dodge({"terrain", "--terrain", "23x17:5", "--robots", "3", "--out", dir.file("t.yaml")});
  ASSERT_EQ(r.status, 0) << r.err;
  const map::Terrain expected = map::generateTerrain({23, 17, 5, 3});
  const map::LoadedMap loaded = map::loadMap(dir.file("t.yaml"));
  ASSERT_EQ(loaded.grid.rows(), 23);
  ASSERT_EQ(loaded.grid.cols(), 17);
  EXPECT_TRUE(std::equal(loaded.grid.blockedMask().begin(), loaded.grid.blockedMask().end(),
                         expected.grid.blockedMask().begin()));
  EXPECT_NE(r.out.find("starts: --starts \""), std::string::npos);

  // A text map keeps the starts, and plans as the terrain would.
  ASSERT_EQ(dodge({"terrain", "--terrain", "23x17:5", "--robots", "3", "--out", dir.file("t.txt")}).status, 0);
  const map::LoadedMap text = map::loadMap(dir.file("t.txt"));
  ASSERT_EQ(text.starts.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(text.grid.id(text.starts[k].cell), expected.starts[k]);
  EXPECT_EQ(dodge({"plan", "--map", dir.file("t.txt"), "--planner", "voronoi"}).status, 0);
}

// On a terrain the tool width is the mini-cell: --tool-width writes the map at that resolution,
// as --resolution does; both at once is refused.
TEST(Cli, TerrainTakesTheToolWidthAsItsMiniCell) {
  TempDir dir;
  ASSERT_EQ(dodge({"terrain", "--terrain", "12x9:2", "--tool-width", "0.4", "--out", dir.file("t.yaml")}).status, 0);
  EXPECT_DOUBLE_EQ(map::loadMap(dir.file("t.yaml")).grid.geometry().resolution, 0.4);
  const Result both = dodge({"terrain", "--terrain", "12x9:2", "--tool-width", "0.4", "--resolution", "0.5", "--out", dir.file("u.yaml")});
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--tool-width: expected it or --resolution, found both"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace dodge::cli
