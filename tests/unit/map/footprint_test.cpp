#include "dodge/map/footprint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>

#include "dodge/core/error.hpp"
#include "dodge/map/map_io.hpp"

namespace dodge::map {
namespace {

MiniCellMask freeMask(int rows, int cols, double resolution) {
  MiniCellMask m;
  m.rows = rows;
  m.cols = cols;
  m.obstacle.assign(static_cast<std::size_t>(rows * cols), 0);
  m.geometry.resolution = resolution;
  m.geometry.image_rows = rows;
  return m;
}

int blockedCount(const MiniCellMask& m) { return static_cast<int>(std::count(m.obstacle.begin(), m.obstacle.end(), 1)); }

TEST(Footprint, InflationBlocksWhatLiesWithinTheRadius) {
  MiniCellMask m = freeMask(9, 9, 0.05);
  m.obstacle[4 * 9 + 4] = 1;
  // 0.1 m is 2 pixels: the centre, 4 at distance 1, 4 at sqrt(2), 4 at 2.
  EXPECT_EQ(blockedCount(applyFootprint(m, {0.0, 0.1}, "m")), 13);
  EXPECT_EQ(blockedCount(applyFootprint(m, {0.0, 0.0}, "m")), 1);
}

// A mini-cell of the tool width is free only when every pixel it overlaps is. Where no placement
// of the grid keeps more free cells, the origin (the lower-left corner) stays, so the strip at the
// top that is narrower than a tool width goes.
TEST(Footprint, ResamplingKeepsTheOriginAndBlocksOnAnyPixel) {
  MiniCellMask m = freeMask(10, 10, 0.1);
  m.geometry.origin_x = 2.0;
  m.geometry.origin_y = -1.0;
  m.obstacle[9 * 10 + 4] = 1;  // bottom row, pixel column 4: x from 0.4 to 0.5 m
  const MiniCellMask out = applyFootprint(m, {0.3, 0.0}, "m");
  ASSERT_EQ(out.rows, 3);
  ASSERT_EQ(out.cols, 3);
  EXPECT_DOUBLE_EQ(out.geometry.resolution, 0.3);
  EXPECT_DOUBLE_EQ(out.geometry.origin_x, 2.0);
  EXPECT_DOUBLE_EQ(out.geometry.origin_y, -1.0);
  EXPECT_EQ(out.geometry.image_rows, 3);
  // Bottom row, mini column 1 (x 0.3 to 0.6 m) holds the obstacle; nothing else is blocked.
  EXPECT_EQ(out.obstacle[2 * 3 + 1], 1);
  EXPECT_EQ(blockedCount(out), 1);
  // The top pixel row (y 0.9 to 1.0 m) is dropped: an obstacle there changes nothing.
  MiniCellMask top = m;
  top.obstacle[0 * 10 + 0] = 1;
  EXPECT_EQ(applyFootprint(top, {0.3, 0.0}, "m").obstacle, out.obstacle);
  // A tool width that is not a multiple of the pixel: 0.25 m spans pixels 0-2, 2-4, ...
  const MiniCellMask odd = applyFootprint(m, {0.25, 0.0}, "m");
  ASSERT_EQ(odd.cols, 4);
  EXPECT_EQ(odd.obstacle[3 * 4 + 1], 1);  // x 0.25-0.5 m overlaps pixel 4
  EXPECT_EQ(odd.obstacle[3 * 4 + 2], 0);  // x 0.5-0.75 m does not
}

// A corridor 4 pixels (one cell) high whose lower edge is 1 pixel above the image's: a grid from
// the corner cuts it in half and keeps no free cell; one pixel higher it holds the whole corridor.
TEST(Footprint, ResamplingPlacesTheGridWhereTheLargestFreeRegionIsLargest) {
  MiniCellMask m = freeMask(13, 16, 0.1);
  m.geometry.origin_x = 2.0;
  m.geometry.origin_y = -1.0;
  for (int r = 0; r < 13; ++r) {
    const int from_bottom = 12 - r;
    const bool corridor = from_bottom >= 1 && from_bottom <= 4;
    for (int c = 0; c < 16; ++c) m.obstacle[static_cast<std::size_t>(r * 16 + c)] = corridor ? 0 : 1;
  }
  const MiniCellMask out = applyFootprint(m, {0.2, 0.0}, "m");
  ASSERT_EQ(out.rows, 6);
  ASSERT_EQ(out.cols, 8);
  EXPECT_DOUBLE_EQ(out.geometry.origin_x, 2.0);
  EXPECT_DOUBLE_EQ(out.geometry.origin_y, -0.9);
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c) {
      EXPECT_EQ(out.obstacle[static_cast<std::size_t>(r * 8 + c)], r >= 4 ? 0 : 1) << "mini-cell " << r << ", " << c;
    }
  }
  const CellGrid grid = CellGrid::fromMiniCells(out.rows, out.cols, out.obstacle, out.geometry);
  EXPECT_EQ(grid.freeCount(), 4);
  // Rotated by the origin's yaw, the grid moves along the image's own axes.
  m.geometry.origin_yaw = std::numbers::pi / 2;
  const MiniCellMask turned = applyFootprint(m, {0.2, 0.0}, "m");
  EXPECT_NEAR(turned.geometry.origin_x, 2.0 - 0.1, 1e-12);
  EXPECT_NEAR(turned.geometry.origin_y, -1.0, 1e-12);
}

TEST(Footprint, BadValuesAreNamed) {
  const MiniCellMask m = freeMask(10, 10, 0.1);
  try {
    applyFootprint(m, {0.05, 0.0}, "depot.yaml");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("depot.yaml: tool width: expected at least the map's resolution, 0.1 m, found 0.05 m"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(applyFootprint(m, {0.6, 0.0}, "m"), UsageError);  // 1 x 1 mini-cells
  EXPECT_THROW(applyFootprint(m, {0.2, -1.0}, "m"), UsageError);
}

// A text map's cells are 1 m; with a 0.5 m radius every cell next to a wall is blocked, and the
// starts move to the cells holding their poses.
TEST(Footprint, TextMapsAreInflatedAndTheirStartsFollow) {
  const LoadedMap m = parseTextMap(
      "......\n"
      "..0...\n"
      "......\n"
      "#....1\n",
      "site");
  const LoadedMap wide = withFootprint(m, {1.0, 0.0});  // 1 m mini-cells: 3 x 2 cells
  EXPECT_EQ(wide.grid.rows(), 2);
  EXPECT_EQ(wide.grid.cols(), 3);
  ASSERT_EQ(wide.starts.size(), 2U);
  EXPECT_EQ(wide.starts[0].cell, (Cell{0, 1}));
  EXPECT_EQ(wide.starts[1].cell, (Cell{1, 2}));
  EXPECT_TRUE(wide.grid.blocked(wide.grid.id({1, 0})));  // the cell holding the wall
  try {
    withFootprint(parseTextMap("...#\n...1\n", "corner"), {0.0, 0.5});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot 1 at pose [3.5, 0.5]: expected a free cell with the robot's footprint"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace dodge::map
