#include "dodge/map/reachable.hpp"

#include <gtest/gtest.h>

#include "dodge/map/map_io.hpp"

namespace dodge::map {
namespace {

// Free space outside the walls (the left column), a closed room (bottom right) and a speck: none
// reachable from the start inside.
const char* const kYard =
    ".#####\n"
    ".#0..#\n"
    ".#####\n"
    "..#..#\n"
    "#.#.##\n";

TEST(ReachableArea, BlocksWhatNoStartReachesAndListsItsRegions) {
  const LoadedMap m = parseTextMap(kYard, "yard");
  const std::vector<CellId> starts{m.grid.id(m.starts[0].cell)};
  const ReachableArea area = reachableArea(m.grid, starts);
  EXPECT_EQ(area.grid.freeCount(), 3);
  EXPECT_EQ(area.unreachable.size(), 9U);
  ASSERT_EQ(area.regions.size(), 2U);
  // Largest first: the strip outside the walls, then the room.
  EXPECT_EQ(area.regions[0].cells, 6);
  EXPECT_EQ(area.regions[0].first, (Cell{0, 0}));
  EXPECT_EQ(area.regions[0].last, (Cell{4, 1}));
  EXPECT_EQ(area.regions[1].cells, 3);
  EXPECT_EQ(area.regions[1].first, (Cell{3, 3}));
  EXPECT_EQ(area.regions[1].last, (Cell{4, 4}));
  for (const CellId c : area.unreachable) EXPECT_TRUE(area.grid.blocked(c));
  EXPECT_EQ(area.grid.geometry().resolution, m.grid.geometry().resolution);
}

TEST(ReachableArea, AConnectedMapIsKept) {
  const LoadedMap m = parseTextMap("0..\n.#.\n...\n", "ring");
  const ReachableArea area = reachableArea(m.grid, std::vector<CellId>{0});
  EXPECT_TRUE(area.unreachable.empty());
  EXPECT_EQ(area.grid.freeCount(), m.grid.freeCount());
}

TEST(LargestFreeRegion, KeepsOnlyTheLargestRegion) {
  const LoadedMap m = parseTextMap(kYard, "yard");
  const CellGrid largest = largestFreeRegion(m.grid);
  EXPECT_EQ(largest.freeCount(), 6);  // the strip outside the walls
  EXPECT_TRUE(largest.isFree(m.grid.id({4, 1})));
  EXPECT_TRUE(largest.blocked(m.grid.id({1, 2})));
}

}  // namespace
}  // namespace dodge::map
