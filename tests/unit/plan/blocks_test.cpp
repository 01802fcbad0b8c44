#include "dodge/plan/blocks.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/metrics.hpp"
#include "partition_support.hpp"

namespace dodge::plan {
namespace {

using testing_support::makeBaseline;
using testing_support::partitionOf;

// What the projection promises: every free cell held, each subarea 4-connected and holding its
// start.
testing::AssertionResult isValidProjection(const map::CellGrid& grid, const std::vector<map::CellId>& starts,
                                           const Partition& p) {
  if (!computeMetrics(grid, p).full_coverage) return testing::AssertionFailure() << "a free cell is not held";
  const map::CellGraph graph(grid);
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const auto& cells = p.subareas[k].cells;
    if (!std::binary_search(cells.begin(), cells.end(), starts[k])) return testing::AssertionFailure() << "robot " << k << " lost its start";
    if (!graph.isConnected(cells)) return testing::AssertionFailure() << "robot " << k << "'s subarea is split";
  }
  return testing::AssertionSuccess();
}

TEST(BlockGrid, ABlockIsFreeWhenAnyOfItsCellsIs) {
  const map::CellGrid grid = map::parseTextMap(
                                 "##...\n"
                                 "##...\n"
                                 "#####\n",
                                 "t")
                                 .grid;
  const BlockGrid blocks(grid, 2);
  ASSERT_EQ(blocks.coarse().rows(), 2);  // ceil(3 / 2)
  ASSERT_EQ(blocks.coarse().cols(), 3);  // ceil(5 / 2)
  EXPECT_TRUE(blocks.coarse().blocked(0));
  EXPECT_TRUE(blocks.coarse().isFree(1));  // (0..1, 2..3): all free
  EXPECT_TRUE(blocks.coarse().isFree(2));  // the last, partial column
  EXPECT_TRUE(blocks.coarse().blocked(3)); // the partial last row is all obstacles
  EXPECT_EQ(blocks.blockOf(grid.id({1, 4})), 2);
  EXPECT_EQ(blocks.freeCells(1), (std::vector<map::CellId>{grid.id({0, 2}), grid.id({0, 3}), grid.id({1, 2}), grid.id({1, 3})}));
  EXPECT_THROW(BlockGrid(grid, 0), std::invalid_argument);
}

TEST(BlockGrid, AutoSizeKeepsTheCoarseGridSmall) {
  EXPECT_EQ(autoBlockSize(20, 20, 20), 1);  // 400 nodes: cell level
  EXPECT_EQ(autoBlockSize(49, 49, 20), 3);  // 17 x 17 = 289
  EXPECT_EQ(autoBlockSize(256, 256, 100), 9);  // 29 x 29 = 841 <= 1000 nodes, 10 per robot
  for (const int side : {21, 49, 128, 256, 1000}) {
    const int b = autoBlockSize(side, side, 8);
    const int coarse = (side + b - 1) / b;
    EXPECT_LE(coarse * coarse, kAutoBlockNodes) << side;
    const int finer = (side + b - 2) / (b - 1);
    EXPECT_GT(finer * finer, kAutoBlockNodes) << side;  // b is the smallest such size
  }
  const map::CellGrid grid(49, 49, std::vector<std::uint8_t>(49 * 49, 0));
  EXPECT_EQ(chooseBlockSize(grid, 20, 0), 3);
  EXPECT_EQ(chooseBlockSize(grid, 20, 5), 5);
}

// Robot 0 chose the left block, robot 1 the right one; a wall inside the left block cuts its
// bottom-left corner off from robot 0's start, so that corner goes to robot 1, whose cells it
// touches.
TEST(ProjectBlocks, CellsAWallCutsOffGoToASubareaTheyTouch) {
  const map::CellGrid grid = map::parseTextMap(
                                 "....\n"
                                 "##..\n"
                                 "..#.\n"
                                 "....\n",
                                 "t")
                                 .grid;
  //  blocks: 0 = rows 0-1 cols 0-1, 1 = rows 0-1 cols 2-3, 2 = rows 2-3 cols 0-1, 3 = rows 2-3 cols 2-3
  const BlockGrid blocks(grid, 2);
  const std::vector<map::CellId> starts{grid.id({0, 0}), grid.id({0, 3})};
  const Partition coarse = partitionOf({{0, 2}, {1, 3}});
  const Projection p = projectBlocks(blocks, starts, coarse);
  EXPECT_TRUE(isValidProjection(grid, starts, p.partition));
  // Block 2 is robot 0's, but its cells reach robot 0's start only through robot 1's blocks.
  EXPECT_EQ(p.partition.subareas[0].cells, (std::vector<map::CellId>{grid.id({0, 0}), grid.id({0, 1})}));
  EXPECT_EQ(p.handed_over, 4);
  EXPECT_TRUE(std::binary_search(p.partition.subareas[1].cells.begin(), p.partition.subareas[1].cells.end(), grid.id({3, 0})));
}

// Seeded terrains projected from a coarse Voronoi split at several block sizes: the walls inside
// blocks never leave a subarea split, without its start, or a free cell unheld; two robots
// starting in one block both hold it.
TEST(ProjectBlocks, KeepsSubareasConnectedOnSeededTerrains) {
  const auto voronoi = makeBaseline("voronoi");
  int handed_over = 0;
  int shared_starts = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const map::Terrain t = map::generateTerrain({30, 26, seed, 8, 0.25});
    for (const int b : {2, 3, 5}) {
      const BlockGrid blocks(t.grid, b);
      const std::vector<map::CellId> coarse_starts = blocks.blocksOf(t.starts);
      // Voronoi needs distinct starts: robots sharing a block take the first one's cells.
      std::vector<map::CellId> distinct = coarse_starts;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      shared_starts += static_cast<int>(coarse_starts.size() - distinct.size());
      const Partition split = voronoi->plan({&blocks.coarse(), distinct, seed});
      Partition coarse;
      for (const map::CellId s : coarse_starts) {
        const auto k = static_cast<std::size_t>(std::lower_bound(distinct.begin(), distinct.end(), s) - distinct.begin());
        coarse.subareas.push_back(split.subareas[k]);
      }
      const Projection p = projectBlocks(blocks, t.starts, coarse);
      EXPECT_TRUE(isValidProjection(t.grid, t.starts, p.partition)) << "seed " << seed << " block " << b;
      handed_over += p.handed_over;
    }
  }
  EXPECT_GT(handed_over, 0);    // 25% obstacles do cut cells off inside blocks
  EXPECT_GT(shared_starts, 0);  // and some robots start in one block
}

TEST(ProjectBlocks, ASubareaWithoutItsStartsBlockIsRefused) {
  const map::CellGrid grid(4, 4, std::vector<std::uint8_t>(16, 0));
  const BlockGrid blocks(grid, 2);
  EXPECT_THROW(projectBlocks(blocks, std::vector<map::CellId>{0, 15}, partitionOf({{1}, {3}})), PlanningError);
  EXPECT_THROW(projectBlocks(blocks, std::vector<map::CellId>{0, 15}, partitionOf({{0}})), PlanningError);
}

}  // namespace
}  // namespace dodge::plan
