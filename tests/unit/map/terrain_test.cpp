#include "dodge/map/terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::map {
namespace {

// The checksum of a fixed seed is pinned: the same terrain on every machine and library.
TEST(Terrain, FixedSeedGivesFixedTerrain) {
  const Terrain t = generateTerrain({49, 49, 7, 8});
  EXPECT_EQ(terrainChecksum(t.grid, t.starts), 11265937515995103546ULL);
  const Terrain small = generateTerrain({10, 10, 1, 3});
  EXPECT_EQ(terrainChecksum(small.grid, small.starts), 6045483972170231204ULL);
}

TEST(Terrain, SameSeedSameTerrainOtherSeedOther) {
  const Terrain a = generateTerrain({20, 30, 99, 5});
  const Terrain b = generateTerrain({20, 30, 99, 5});
  const Terrain c = generateTerrain({20, 30, 100, 5});
  EXPECT_EQ(terrainChecksum(a.grid, a.starts), terrainChecksum(b.grid, b.starts));
  EXPECT_NE(terrainChecksum(a.grid, a.starts), terrainChecksum(c.grid, c.starts));
}

TEST(Terrain, ObstacleShareConnectivityAndStartsOnManySeeds) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const int side = 5 + static_cast<int>(seed % 40);
    const Terrain t = generateTerrain({side, side + 3, seed, 6});
    const int cells = side * (side + 3);
    ASSERT_EQ(cells - t.grid.freeCount(), static_cast<int>(std::lround(0.1 * cells))) << "seed " << seed;
    ASSERT_TRUE(CellGraph(t.grid).freeSpaceConnected()) << "seed " << seed;
    ASSERT_EQ(t.starts.size(), 6U);
    std::set<CellId> distinct(t.starts.begin(), t.starts.end());
    ASSERT_EQ(distinct.size(), 6U) << "seed " << seed;
    for (CellId s : t.starts) ASSERT_TRUE(t.grid.isFree(s)) << "seed " << seed;
  }
}

TEST(Terrain, RejectsImpossibleSpecs) {
  EXPECT_THROW(generateTerrain({0, 5, 1, 1}), UsageError);
  EXPECT_THROW(generateTerrain({3, 3, 1, 9}), UsageError);  // 8 free cells
  TerrainSpec spec{10, 10, 1, 2};
  spec.obstacle_fraction = 0.95;
  EXPECT_THROW(generateTerrain(spec), UsageError);
}

TEST(Terrain, ParsesSpecAndNamesWhatIsWrong) {
  const TerrainSpec s = parseTerrainSpec("49x40:7", "--terrain");
  EXPECT_EQ(s.rows, 49);
  EXPECT_EQ(s.cols, 40);
  EXPECT_EQ(s.seed, 7U);
  try {
    parseTerrainSpec("49x4a:7", "--terrain");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("cols: expected a non-negative integer, found '4a'"), std::string::npos) << e.what();
  }
  try {
    parseTerrainSpec("49-49", "--terrain");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("expected ROWSxCOLS:SEED, found '49-49'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseTerrainSpec("0x5:1", "--terrain"), UsageError);
}

}  // namespace
}  // namespace dodge::map
