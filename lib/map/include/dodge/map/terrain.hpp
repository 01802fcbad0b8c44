#pragma once
// Outdoor-like terrain, as in the paper's experiments (section V-A, after Zheng et al. 2005):
// r x c cells, a fraction (10%) of them obstacles placed at random, the free cells one
// 4-connected component, and m distinct random start cells. Everything comes from one seed
// through dodge::Rng, so a seed gives the same terrain on every machine.

#include <cstdint>
#include <string_view>
#include <vector>

#include "dodge/core/rng.hpp"
#include "dodge/map/cell_grid.hpp"

namespace dodge::map {

struct TerrainSpec {
  int rows = 0;
  int cols = 0;
  std::uint64_t seed = 1;
  int robots = 0;                  // start cells to draw
  double obstacle_fraction = 0.1;  // of all cells, rounded to the nearest whole cell
  double resolution = 1.0;         // metres per mini-cell of the generated map
};

struct Terrain {
  CellGrid grid;
  std::vector<CellId> starts;  // starts[k] is robot k's start
};

// Obstacles are placed one at a time on random free cells; a placement that would split the free
// space is skipped (the "repair"), so the count is exact and the free space stays connected.
// Throws dodge::UsageError when the spec is impossible (no rows, fraction outside [0, 0.9],
// more robots than free cells).
Terrain generateTerrain(const TerrainSpec& spec);

// `robots` distinct free cells drawn uniformly with `rng`, in draw order. Throws
// dodge::UsageError when the grid has fewer free cells than robots.
std::vector<CellId> drawStarts(const CellGrid& grid, int robots, Rng& rng);

// "ROWSxCOLS:SEED" (e.g. "49x49:7"); throws dodge::UsageError naming `field` (where the text came
// from) and what is wrong.
TerrainSpec parseTerrainSpec(std::string_view text, std::string_view field);

// FNV-1a over the blocked mask, the grid size and the starts: a fingerprint for determinism tests.
std::uint64_t terrainChecksum(const CellGrid& grid, const std::vector<CellId>& starts);

}  // namespace dodge::map
