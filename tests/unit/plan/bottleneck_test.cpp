// The bound one-cell passages put on every connected split without shared cells.

#include <gtest/gtest.h>

#include <vector>

#include "dodge/map/map_io.hpp"
#include "dodge/plan/bottleneck.hpp"

namespace {

using dodge::map::CellId;
using dodge::map::parseTextMap;
using dodge::plan::bottleneckBound;

std::vector<CellId> startsOf(const dodge::map::LoadedMap& m) {
  std::vector<CellId> starts;
  for (const auto& s : m.starts) starts.push_back(m.grid.id(s.cell));
  return starts;
}

TEST(Bottleneck, AnOpenMapIsBoundOnlyByTheRounding) {
  const auto m = parseTextMap("0...\n....\n...1\n", "open");
  const auto b = bottleneckBound(m.grid, startsOf(m));
  EXPECT_EQ(b.passage, dodge::map::kNoCell);
  EXPECT_EQ(b.free_cells, 12);
  EXPECT_EQ(b.cells, 6);
  EXPECT_DOUBLE_EQ(b.ratio(), 1.0);
}

TEST(Bottleneck, ARoomBehindADoorWithNoStartGoesToOneRobot) {
  // A 3x3 room (9 cells) behind the door cell (1, 3), itself behind (1, 2); both robots start
  // outside: whoever holds (1, 2) holds the door and the room as well.
  const auto m = parseTextMap(
      "0..#...\n"
      "....a..\n"
      "1..#...\n",
      "room");
  // 'a' is robot 10's start: keep two robots only, outside the room.
  std::vector<CellId> starts{m.grid.id({0, 0}), m.grid.id({2, 0})};
  const auto b = bottleneckBound(m.grid, starts);
  EXPECT_EQ(b.free_cells, 19);
  EXPECT_EQ(b.behind, 10);
  EXPECT_EQ(b.passage, m.grid.id({1, 2}));
  EXPECT_EQ(b.cells, 11);  // the room, its door and the cell before it
  EXPECT_NEAR(b.ratio(), 11.0 * 2 / 19, 1e-12);
  // A robot starting in the room lifts the bound: the room can be its own.
  const auto inside = bottleneckBound(m.grid, std::vector<CellId>{m.grid.id({0, 0}), m.grid.id({1, 5})});
  EXPECT_EQ(inside.passage, dodge::map::kNoCell);
  EXPECT_EQ(inside.cells, 10);  // ceil(19 / 2)
}

TEST(Bottleneck, ARoomOnEitherSideOfTheStartsBinds) {
  // Both robots start in the right room; the left room and its door hang off (1, 4).
  std::vector<std::string> rows{"...#...", ".......", "...#..."};
  std::string text;
  for (const auto& r : rows) text += r + "\n";
  const auto m = parseTextMap(text, "rooms");
  const auto b = bottleneckBound(m.grid, std::vector<CellId>{m.grid.id({0, 6}), m.grid.id({2, 6})});
  EXPECT_EQ(b.behind, 10);
  EXPECT_EQ(b.passage, m.grid.id({1, 4}));
  EXPECT_EQ(b.cells, 11);
  // A corridor of free cells behind a chain of cut cells: the deepest-binding one counts most.
  const auto chain = parseTextMap("0....\n#####\n", "corridor");
  const auto c = bottleneckBound(chain.grid, startsOf(chain));
  EXPECT_EQ(c.cells, 5);  // one robot, all 5 cells
}

}  // namespace
