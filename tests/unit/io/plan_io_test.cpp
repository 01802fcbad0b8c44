#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "dodge/io/plan_json.hpp"
#include "dodge/io/plan_svg.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::io {
namespace {

// 0 1 #
// 3 4 5   robot 7 holds {0, 1, 3}, robot 9 holds {3, 4, 5}: cell 3 overlaps.
struct Fixture {
  map::CellGrid grid = map::parseTextMap("..#\n...\n", "tiny").grid;
  PlanRecord record;
  Fixture() {
    record.planner = "hand";
    record.map_source = "tiny";
    record.grid = &grid;
    record.robot_ids = {7, 9};
    record.starts = {0, 5};
    record.partition.subareas = {{{0, 1, 3}}, {{3, 4, 5}}};
    record.metrics = plan::computeMetrics(grid, record.partition);
    record.routes = {{7, route::buildStcRoute(grid, record.partition.subareas[0].cells, 0)},
                     {9, route::buildStcRoute(grid, record.partition.subareas[1].cells, 5)}};
  }
};

TEST(PlanJson, HoldsMetricsSubareasAndRoutes) {
  const Fixture f;
  const nlohmann::json j = planToJson(f.record);
  EXPECT_EQ(j["planner"], "hand");
  EXPECT_EQ(j["map"]["rows"], 2);
  EXPECT_EQ(j["map"]["cols"], 3);
  EXPECT_EQ(j["metrics"]["overlap_cells"], 1);
  EXPECT_DOUBLE_EQ(j["metrics"]["ratio"].get<double>(), 12.0 / 10.0);
  EXPECT_TRUE(j["metrics"]["full_coverage"].get<bool>());
  ASSERT_EQ(j["subareas"].size(), 2U);
  EXPECT_EQ(j["subareas"][0]["robot"], 7);
  EXPECT_EQ(j["subareas"][1]["start"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["subareas"][0]["cells"], nlohmann::json::parse("[[0,0],[0,1],[1,0]]"));
  ASSERT_EQ(j["routes"].size(), 2U);
  EXPECT_EQ(j["routes"][1]["robot"], 9);
  EXPECT_EQ(j["routes"][1]["waypoints"].size(), 12U);
}

// Cells the picture's rects cover (runs of a row are one rect), the hatches or the fills; the
// first rect's height is a cell.
int cellsDrawn(const std::string& svg, bool hatches) {
  double area = 0.0, cell = 0.0;
  for (std::size_t p = svg.find("<rect x="); p != std::string::npos; p = svg.find("<rect x=", p + 1)) {
    const std::size_t end = svg.find("/>", p);
    const std::string rect = svg.substr(p, end - p);
    const auto number = [&](const std::string& key) { return std::stod(rect.substr(rect.find(key) + key.size())); };
    if (cell == 0.0) cell = number("height=\"");
    if ((rect.find("url(#overlap)") != std::string::npos) != hatches) continue;
    area += number("width=\"") * number("height=\"");
  }
  return cell == 0.0 ? 0 : static_cast<int>(std::lround(area / (cell * cell)));
}

TEST(PlanSvg, DrawsEveryCellTheOverlapTheRoutesAndTheStarts) {
  const Fixture f;
  const std::string svg = planToSvg(f.record);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0U);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(cellsDrawn(svg, false), 6);  // every cell
  EXPECT_EQ(cellsDrawn(svg, true), 1);   // one hatch over the overlapping cell
  EXPECT_NE(svg.find("fill=\"#404040\""), std::string::npos);  // the obstacle
  EXPECT_NE(svg.find("fill=\"url(#overlap)\""), std::string::npos);
  EXPECT_NE(svg.find(robotColour(0)), std::string::npos);
  EXPECT_NE(svg.find(robotColour(1)), std::string::npos);
  std::size_t polygons = 0;
  for (std::size_t p = svg.find("<polygon"); p != std::string::npos; p = svg.find("<polygon", p + 1)) ++polygons;
  EXPECT_EQ(polygons, 2U);
  EXPECT_NE(svg.find(">7</text>"), std::string::npos);
  EXPECT_NE(svg.find(">9</text>"), std::string::npos);
}

// A free 2x2 room in a 30x30 map of unknown space: the picture shows the room with a margin of 2
// cells (6x6 cells drawn), unreachable cells in their colour, and a scale bar in metres.
TEST(PlanSvg, CropsToTheKnownAreaAndHasAScaleBar) {
  std::string text;
  for (int r = 0; r < 30; ++r) text += std::string(30, '#') + "\n";
  text[10 * 31 + 10] = text[10 * 31 + 11] = text[11 * 31 + 10] = '.';
  text[11 * 31 + 11] = '.';
  const map::CellGrid full = map::parseTextMap(text, "room").grid;
  // The room's last cell is unreachable: blocked in the planned grid, listed apart.
  std::vector<std::uint8_t> blocked(full.blockedMask().begin(), full.blockedMask().end());
  const map::CellId far = full.id({11, 11});
  blocked[static_cast<std::size_t>(far)] = 1;
  const map::CellGrid grid(30, 30, blocked, full.geometry());
  PlanRecord record;
  record.planner = "hand";
  record.grid = &grid;
  record.robot_ids = {0};
  record.starts = {grid.id({10, 10})};
  record.partition.subareas = {{{grid.id({10, 10}), grid.id({10, 11}), grid.id({11, 10})}}};
  record.metrics = plan::computeMetrics(grid, record.partition);
  record.unreachable = {far};
  const std::string svg = planToSvg(record);
  EXPECT_EQ(cellsDrawn(svg, false), 36);  // rows and columns 8 to 13
  EXPECT_NE(svg.find("fill=\"#f2c48d\""), std::string::npos);  // the unreachable cell
  EXPECT_NE(svg.find("1 free cells unreachable (orange)"), std::string::npos);
  EXPECT_NE(svg.find(" m</text>"), std::string::npos);  // the scale bar: 6 cells of 1 m, a 1 m bar
  EXPECT_NE(svg.find(">1 m</text>"), std::string::npos);
}

TEST(PlanSvg, RobotColoursAreDistinctForTwentyRobots) {
  std::set<std::string> colours;
  for (int k = 0; k < 40; ++k) colours.insert(robotColour(k));
  EXPECT_EQ(colours.size(), 40U);
}

}  // namespace
}  // namespace dodge::io
