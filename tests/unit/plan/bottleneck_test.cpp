// The bound narrow passages (cuts of one to three cells) put on every connected split without
// shared cells.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/bottleneck.hpp"
#include "dodge/plan/darp_planner.hpp"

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
  EXPECT_TRUE(b.passage.empty());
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
  EXPECT_EQ(b.passage, std::vector<CellId>{m.grid.id({1, 2})});
  EXPECT_EQ(b.cells, 11);  // the room, its door and the cell before it
  EXPECT_NEAR(b.ratio(), 11.0 * 2 / 19, 1e-12);
  // A robot starting in the room lifts the bound: the room can be its own.
  const auto inside = bottleneckBound(m.grid, std::vector<CellId>{m.grid.id({0, 0}), m.grid.id({1, 5})});
  EXPECT_TRUE(inside.passage.empty());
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
  EXPECT_EQ(b.passage, std::vector<CellId>{m.grid.id({1, 4})});
  EXPECT_EQ(b.cells, 11);
  // A corridor of free cells behind a chain of cut cells: the deepest-binding one counts most.
  const auto chain = parseTextMap("0....\n#####\n", "corridor");
  const auto c = bottleneckBound(chain.grid, startsOf(chain));
  EXPECT_EQ(c.cells, 5);  // one robot, all 5 cells
}

// A hall of 5 columns with robots 0-4 on its first row and one more per door row, and a room of 5
// columns behind a door `width` cells wide (column 5): whoever enters the room holds a cell of
// the door or of the cells just before it, so `width` robots at most hold the room, the door and
// those cells. The cut just before the door binds: 20 + width room and door cells behind it.
dodge::map::LoadedMap doorMap(int width) {
  std::string text = "01234#.....\n";
  for (int r = 0; r < width; ++r) text += std::to_string(5 + r) + "..........\n";
  text += ".....#.....\n";
  return parseTextMap(text, "door");
}

TEST(Bottleneck, AtMostAsManyRobotsAsTheDoorIsWideEnterTheRoomBehindIt) {
  struct Case {
    int width;
    int free_cells;
    int cells;  // ceil((behind + width) / width)
  };
  for (const Case c : {Case{2, 42, 12}, Case{3, 53, 11}}) {
    const auto m = doorMap(c.width);
    const auto b = bottleneckBound(m.grid, startsOf(m));
    EXPECT_EQ(b.free_cells, c.free_cells) << c.width;
    EXPECT_EQ(b.cells, c.cells) << c.width;  // against ceil(F / m) = 6 and 7
    EXPECT_GE(b.behind, 20 + c.width) << c.width;
    EXPECT_EQ(b.behind_starts, 0) << c.width;
    EXPECT_EQ(b.passage.size(), static_cast<std::size_t>(c.width)) << c.width;
  }
  EXPECT_EQ(bottleneckBound(doorMap(2).grid, startsOf(doorMap(2))).passage,
            (std::vector<CellId>{doorMap(2).grid.id({1, 4}), doorMap(2).grid.id({2, 4})}));
  // One more robot starting in the room: three robots for its 24 cells.
  const auto m = doorMap(2);
  std::vector<CellId> starts = startsOf(m);
  starts.push_back(m.grid.id({3, 10}));
  const auto in_room = bottleneckBound(m.grid, starts);
  EXPECT_EQ(in_room.cells, 8);  // ceil(24 / 3), against ceil(42 / 8) = 6
  EXPECT_EQ(in_room.behind_starts, 1);
}

// The bound holds for every partition into connected subareas without shared cells: never above
// the largest subarea of a real plan (DARP's, balanced), on small seeded terrains with many
// robots, where narrow passages are common.
TEST(Bottleneck, NeverAboveAPlanThatExists) {
  int binding = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const dodge::map::Terrain t = dodge::map::generateTerrain({.rows = 10, .cols = 10, .seed = seed, .robots = 8, .obstacle_fraction = 0.2});
    const auto b = bottleneckBound(t.grid, t.starts);
    const dodge::plan::Problem problem{&t.grid, t.starts, seed};
    const dodge::plan::Partition p = dodge::plan::DarpPlanner().plan(problem);
    std::size_t largest = 0;
    for (const auto& sub : p.subareas) largest = std::max(largest, sub.cells.size());
    EXPECT_LE(b.cells, static_cast<int>(largest)) << "seed " << seed;
    binding += b.passage.empty() ? 0 : 1;
  }
  EXPECT_GT(binding, 0) << "no terrain had a binding passage: the test shows nothing";
}

}  // namespace
