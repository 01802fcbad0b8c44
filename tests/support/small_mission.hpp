#pragma once
// A small mission for protocol and monitor tests: an 8x8-cell generated terrain (seed 3) with
// four robots, ids 0..3, on the free cells nearest its corners.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "dodge/config/mission.hpp"
#include "dodge/map/terrain.hpp"

namespace dodge::testing_support {

inline config::Mission smallMission() {
  map::TerrainSpec spec;
  spec.rows = 8;
  spec.cols = 8;
  spec.seed = 3;
  const map::CellGrid grid = map::generateTerrain(spec).grid;
  const auto freeNear = [&](int row, int col, int dr, int dc) {
    for (int k = 0; k < 8; ++k) {
      for (int j = 0; j <= k; ++j) {
        const map::Cell c{row + dr * j, col + dc * (k - j)};
        if (grid.isFree(grid.id(c))) return c;
      }
    }
    throw std::runtime_error("smallMission: no free cell near a corner");
  };
  const map::Cell corners[] = {freeNear(0, 0, 1, 1), freeNear(0, 7, 1, -1), freeNear(7, 0, -1, 1),
                               freeNear(7, 7, -1, -1)};
  std::string yaml = "map:\n  terrain: {rows: 8, cols: 8, seed: 3}\nrobots:\n";
  for (int k = 0; k < 4; ++k) {
    yaml += "  - id: " + std::to_string(k) + "\n    start: {cell: [" + std::to_string(corners[k].row) + ", " +
            std::to_string(corners[k].col) + "]}\n";
  }
  return config::parseMission(yaml, "small-mission.yaml", std::filesystem::temp_directory_path());
}

}  // namespace dodge::testing_support
