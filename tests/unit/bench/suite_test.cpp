// The table-reproduction suite end to end on tiny terrains: every planner's row present, full
// coverage, numbers within their definitions, and results independent of the thread count.
#include "dodge/bench/suite.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "dodge/core/error.hpp"
#include "dodge/map/terrain.hpp"
#include "temp_dir.hpp"

namespace dodge::bench {
namespace {

SuiteSpec tinyTable1(int threads) {
  SuiteSpec spec = defaultSpec("table1");
  spec.rows = 8;
  spec.cols = 8;
  spec.robots = {2, 3};
  spec.runs = 3;
  spec.threads = threads;
  return spec;
}

// runs.csv without its plan_seconds column (the one measured value).
std::string withoutTimes(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (line.back() == ',') fields.push_back("");
    fields.erase(fields.begin() + 13);  // plan_seconds
    for (const auto& f : fields) out += f + ",";
    out += "\n";
  }
  return out;
}

TEST(Suite, TinyTable1HasEveryPlannersRowsWithinTheirDefinitions) {
  const SuiteResult result = runSuite(tinyTable1(2));
  const std::vector<Summary> summary = summarize(result);
  ASSERT_EQ(summary.size(), 2u * 5u);
  ASSERT_EQ(result.runs.size(), 2u * 5u * 3u);
  for (const RunResult& r : result.runs) {
    const map::Terrain t = map::generateTerrain({8, 8, r.seed, r.robots});
    const plan::Metrics& m = r.metrics;
    const std::string where = result.spec.entries[static_cast<std::size_t>(r.entry)].label + " robots " +
                              std::to_string(r.robots) + " seed " + std::to_string(r.seed);
    EXPECT_TRUE(m.full_coverage) << where;
    EXPECT_EQ(m.uncovered_cells, 0) << where;
    EXPECT_DOUBLE_EQ(m.ideal_max, 4.0 * t.grid.freeCount() / r.robots) << where;
    EXPECT_GE(m.ratio, 1.0) << where;
    EXPECT_LE(m.ratio, r.robots) << where;
    EXPECT_LE(m.min, m.max) << where;
    EXPECT_GE(m.overlap_rate, 0.0) << where;
    EXPECT_LE(m.overlap_rate, r.robots - 1.0) << where;
    EXPECT_GE(m.plan_seconds, 0.0) << where;
    const std::string& planner = result.spec.entries[static_cast<std::size_t>(r.entry)].planner;
    if (planner == "voronoi" || planner == "darp") {
      EXPECT_EQ(m.overlap_cells, 0) << where;
    }
    EXPECT_FALSE(r.team_reward.has_value());
  }
  for (const Summary& s : summary) {
    EXPECT_EQ(s.runs, 3);
    EXPECT_EQ(s.full_coverage_runs, 3);
    EXPECT_GE(s.ratio_mean, 1.0);
    EXPECT_GE(s.ratio_worst, s.ratio_mean);
    EXPECT_LE(s.seconds_p10, s.seconds_median);
    EXPECT_LE(s.seconds_median, s.seconds_p90);
  }
  // The report has a row per planner and team size, and the examples one partition per planner.
  const std::string md = markdownReport(result, summary);
  for (const char* p : {"voronoi", "darp", "mfc", "awstc", "dodge"}) {
    for (const char* m : {" | 2 | 3 |", " | 3 | 3 |"}) EXPECT_NE(md.find(std::string("| ") + p + m), std::string::npos) << p << m << "\n" << md;
  }
  ASSERT_EQ(result.examples.size(), 5u);
  for (const Example& ex : result.examples) {
    EXPECT_EQ(ex.robots, 2);
    EXPECT_EQ(ex.partition.subareas.size(), 2u);
  }
  const std::string chart = barChartSvg(result, summary, Measure::kPlanSeconds);
  EXPECT_EQ(chart.rfind("<svg", 0), 0u);
  EXPECT_NE(chart.find("log axis"), std::string::npos);
}

TEST(Suite, ResultsDoNotDependOnTheThreadCount) {
  const SuiteResult one = runSuite(tinyTable1(1));
  const SuiteResult three = runSuite(tinyTable1(3));
  EXPECT_EQ(withoutTimes(runsCsv(one)), withoutTimes(runsCsv(three)));
}

TEST(Suite, AblationScoresEachVariantsTeamReward) {
  SuiteSpec spec = defaultSpec("ablation");
  spec.rows = 8;
  spec.cols = 8;
  spec.runs = 2;
  spec.threads = 2;
  // The shipped policy twice: both columns must score the same.
  spec.entries = {{"a", "dodge", {}}, {"b", "dodge", {}}};
  const SuiteResult result = runSuite(spec);
  const std::vector<Summary> summary = summarize(result);
  ASSERT_EQ(summary.size(), 2u);
  ASSERT_TRUE(summary[0].team_reward_mean.has_value());
  EXPECT_LE(*summary[0].team_reward_mean, 0.0);
  EXPECT_EQ(*summary[0].team_reward_mean, *summary[1].team_reward_mean);
  EXPECT_NE(markdownReport(result, summary).find("| a | yes | yes | 4 | 2 |"), std::string::npos);
}

TEST(Suite, PaperTable1FiguresAreThePublishedOnes) {
  const auto awstc = paperTable1("awstc", 14);
  ASSERT_TRUE(awstc.has_value());
  EXPECT_DOUBLE_EQ(awstc->ratio, 1.073);
  EXPECT_STREQ(awstc->overlap, "< 7.33%");
  EXPECT_DOUBLE_EQ(paperTable1("dodge", 20)->max, 496);
  EXPECT_FALSE(paperTable1("voronoi", 8).has_value());
  EXPECT_FALSE(paperTable1("darp", 9).has_value());
}

TEST(Suite, LearningCurvesPlotEveryVariantAndNameABadRow) {
  const testing_support::TempDir dir;
  const std::string good = (dir.path() / "a.curve.csv").string(), bad = (dir.path() / "b.curve.csv").string();
  std::ofstream(good) << "update,episodes,robots,mean_reward,baseline\n1,32,4,-50,-50\n2,64,4,-40,-45\n";
  std::ofstream(bad) << "update,episodes,robots,mean_reward,baseline\n1,32,4,-50,-50\n2,64,4\n";
  const std::string svg = learningCurvesSvg({{"full", good}, {"none", good}});
  int lines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++lines;
  EXPECT_EQ(lines, 2);
  EXPECT_NE(svg.find(">full</text>"), std::string::npos);
  EXPECT_NE(svg.find(">none</text>"), std::string::npos);
  try {
    learningCurvesSvg({{"full", good}, {"broken", bad}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":3: expected update,episodes,robots,mean_reward,baseline,..., found '2,64,4'");
  }
  EXPECT_THROW(learningCurvesSvg({{"missing", (dir.path() / "none.csv").string()}}), InputError);
}

TEST(Suite, RejectsAnInvalidSpec) {
  SuiteSpec spec = tinyTable1(1);
  spec.runs = 0;
  try {
    runSuite(spec);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "bench: runs: expected at least 1, found 0");
  }
  EXPECT_THROW(defaultSpec("table2"), UsageError);
}

}  // namespace
}  // namespace dodge::bench
