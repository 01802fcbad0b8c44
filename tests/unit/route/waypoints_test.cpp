#include "dodge/route/waypoints.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dodge/core/error.hpp"

namespace dodge::route {
namespace {

using map::CellGrid;
using testing::HasSubstr;

// 2 x 3 cells (4 x 6 mini-cells), 0.5 m per mini-cell, image's lower-left corner at (-1.25, 3).
// Mini-cell (r, c) has its centre at x = -1.25 + (c + 0.5) * 0.5, y = 3 + (4 - r - 0.5) * 0.5.
CellGrid tinyGrid() {
  return CellGrid(2, 3, std::vector<std::uint8_t>(6, 0), map::GridGeometry{.resolution = 0.5, .origin_x = -1.25,
                                                                             .origin_y = 3.0});
}

// Robot 7 covers cell (0, 1), robot 2 cell (1, 0): one STC loop each.
std::vector<RobotRoute> tinyRoutes(const CellGrid& grid) {
  const std::vector<map::CellId> a{grid.id({0, 1})};
  const std::vector<map::CellId> b{grid.id({1, 0})};
  return {{7, buildStcRoute(grid, a, a[0])}, {2, buildStcRoute(grid, b, b[0])}};
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(WaypointsCsv, HeaderAndRowsInWorldCoordinates) {
  const CellGrid grid = tinyGrid();
  std::ostringstream out;
  writeRoutesCsv(out, grid, tinyRoutes(grid));
  EXPECT_EQ(out.str(),
            "robot,seq,mini_row,mini_col,x,y\n"
            "7,0,0,2,0.000000,4.750000\n"
            "7,1,0,3,0.500000,4.750000\n"
            "7,2,1,3,0.500000,4.250000\n"
            "7,3,1,2,0.000000,4.250000\n"
            "2,0,2,0,-1.000000,3.750000\n"
            "2,1,2,1,-0.500000,3.750000\n"
            "2,2,3,1,-0.500000,3.250000\n"
            "2,3,3,0,-1.000000,3.250000\n");
}

TEST(WaypointsCsv, NoRoutesGiveOnlyTheHeader) {
  std::ostringstream out;
  writeRoutesCsv(out, tinyGrid(), {});
  EXPECT_EQ(out.str(), "robot,seq,mini_row,mini_col,x,y\n");
}

TEST(WaypointsCsv, TinyNegativeValuesPrintAsZero) {
  // x of mini-cell (0, 0) = -1e-9 + 0.5e-9: rounds to zero, printed without a sign.
  const CellGrid grid(1, 1, {0}, map::GridGeometry{.resolution = 1e-9, .origin_x = -1e-9});
  const std::vector<map::CellId> one{0};
  const std::vector<RobotRoute> routes{{0, buildStcRoute(grid, one, 0)}};
  std::ostringstream out;
  writeRoutesCsv(out, grid, routes);
  EXPECT_THAT(out.str(), HasSubstr("0,0,0,0,0.000000,0.000000\n"));
  EXPECT_THAT(out.str(), testing::Not(HasSubstr("-0.000000")));
}

TEST(WaypointsJson, OneObjectPerRobot) {
  const CellGrid grid = tinyGrid();
  const nlohmann::json j = routesToJson(grid, tinyRoutes(grid));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2U);
  EXPECT_EQ(j[0]["robot"], 7);
  EXPECT_EQ(j[0]["length"], 4);
  EXPECT_EQ(j[0]["turns"], 4);
  EXPECT_EQ(j[0]["waypoints"].dump(), "[[0.0,4.75],[0.5,4.75],[0.5,4.25],[0.0,4.25]]");
  EXPECT_EQ(j[0]["mini_cells"].dump(), "[[0,2],[0,3],[1,3],[1,2]]");
  EXPECT_EQ(j[1]["robot"], 2);
  EXPECT_EQ(j[1]["waypoints"].dump(), "[[-1.0,3.75],[-0.5,3.75],[-0.5,3.25],[-1.0,3.25]]");
  EXPECT_EQ(j[1]["mini_cells"].dump(), "[[2,0],[2,1],[3,1],[3,0]]");
  EXPECT_EQ(routesToJson(grid, {}).dump(), "[]");
}

TEST(WaypointsFiles, WriteTheSameTextAsTheStreams) {
  const CellGrid grid = tinyGrid();
  const std::vector<RobotRoute> routes = tinyRoutes(grid);
  const std::filesystem::path dir = testing::TempDir();
  const std::filesystem::path csv = dir / "dodge_waypoints_test.csv";
  const std::filesystem::path json = dir / "dodge_waypoints_test.json";
  writeRoutesCsvFile(csv, grid, routes);
  writeRoutesJsonFile(json, grid, routes);
  std::ostringstream expected;
  writeRoutesCsv(expected, grid, routes);
  EXPECT_EQ(readFile(csv), expected.str());
  EXPECT_EQ(nlohmann::json::parse(readFile(json)), routesToJson(grid, routes));
  std::filesystem::remove(csv);
  std::filesystem::remove(json);
}

TEST(WaypointsFiles, UnwritablePathNamesThePath) {
  const CellGrid grid = tinyGrid();
  const std::filesystem::path bad = std::filesystem::path(testing::TempDir()) / "no_such_dir_dodge" / "routes.csv";
  const auto message = [&](auto&& write) {
    try {
      write();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("<no dodge::InputError thrown>");
  };
  EXPECT_THAT(message([&] { writeRoutesCsvFile(bad, grid, tinyRoutes(grid)); }),
              HasSubstr(bad.string() + ": cannot open for writing"));
  EXPECT_THAT(message([&] { writeRoutesJsonFile(bad, grid, tinyRoutes(grid)); }),
              HasSubstr(bad.string() + ": cannot open for writing"));
}

}  // namespace
}  // namespace dodge::route

namespace dodge::route {
namespace {

// A cell's STC loop starts at its top-left mini-cell and runs clockwise: east, south, west, then
// north back to the start; the path's yaw follows each step, the last pose keeping the one before.
TEST(NavPath, PosesCarryTheYawAlongThePath) {
  const CellGrid grid = tinyGrid();
  const std::vector<map::CellId> cells{grid.id({0, 1})};
  const Route route = buildStcRoute(grid, cells, cells[0]);
  ASSERT_EQ(route.waypoints.size(), 4U);
  std::ostringstream out;
  writeNavPath(out, grid, route, "map");
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("header:\n  frame_id: map\ntool_width: 0.500000\nposes:\n", 0), 0U) << text;
  std::size_t poses = 0;
  for (std::size_t p = text.find("  - header:"); p != std::string::npos; p = text.find("  - header:", p + 1)) ++poses;
  EXPECT_EQ(poses, 4U);
  // Mini-cell (0, 2): x = -1.25 + 2.5 * 0.5, y = 3 + 3.5 * 0.5; heading east.
  EXPECT_THAT(text, HasSubstr("position: {x: 0.000000, y: 4.750000, z: 0.0}\n      orientation: {x: 0.0, y: 0.0, z: 0.000000, w: 1.000000}"));
  // Then south: yaw -pi/2.
  EXPECT_THAT(text, HasSubstr("position: {x: 0.500000, y: 4.750000, z: 0.0}\n      orientation: {x: 0.0, y: 0.0, z: -0.707107, w: 0.707107}"));
}

}  // namespace
}  // namespace dodge::route
