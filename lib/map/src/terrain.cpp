#include "dodge/map/terrain.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "dodge/core/error.hpp"
#include "dodge/core/hash.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::map {
namespace {

// Blocking `id` keeps its free 8-neighbourhood in one piece when the free 4-neighbours of `id`
// are joined through the ring of its eight neighbours (a "simple" cell): then no global check
// is needed. Returns false when unsure, in which case the caller runs a BFS.
bool locallySimple(const std::vector<std::uint8_t>& blocked, int rows, int cols, CellId id) {
  const int r = id / cols;
  const int c = id % cols;
  // Ring of 8 neighbours in clockwise order starting at the top.
  constexpr int dr[8] = {-1, -1, 0, 1, 1, 1, 0, -1};
  constexpr int dc[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  bool ring[8];
  for (int k = 0; k < 8; ++k) {
    const int rr = r + dr[k];
    const int cc = c + dc[k];
    ring[k] = rr >= 0 && rr < rows && cc >= 0 && cc < cols && blocked[static_cast<std::size_t>(rr * cols + cc)] == 0;
  }
  // Count runs of free ring cells that contain a 4-neighbour (even index). A diagonal cell only
  // joins two 4-neighbours when both sides of it are free, which a contiguous run captures.
  int runs_with_edge = 0;
  for (int k = 0; k < 8; ++k) {
    if (!ring[k] || ring[(k + 7) % 8]) continue;  // not the start of a run
    bool has_edge = false;
    for (int j = k; ring[j % 8] && j < k + 8; ++j) has_edge = has_edge || (j % 2 == 0);
    runs_with_edge += has_edge ? 1 : 0;
  }
  bool all_free = true;
  for (bool f : ring) all_free = all_free && f;
  return all_free || runs_with_edge <= 1;
}

bool staysConnected(const CellGrid& grid, const CellGraph& graph, CellId removed) {
  CellId seed = kNoCell;
  for (CellId n : graph.neighbours(removed)) {
    if (n != kNoCell) {
      seed = n;
      break;
    }
  }
  if (seed == kNoCell) return true;
  std::vector<std::uint8_t> allowed(static_cast<std::size_t>(grid.size()), 1);
  allowed[static_cast<std::size_t>(removed)] = 0;
  const std::vector<int> d = graph.distances(std::span<const CellId>(&seed, 1), allowed);
  for (CellId id = 0; id < grid.size(); ++id) {
    if (id != removed && grid.isFree(id) && d[static_cast<std::size_t>(id)] == kUnreachable) return false;
  }
  return true;
}

std::uint64_t parseUnsigned(std::string_view field, std::string_view text, std::string_view what, std::string_view whole) {
  std::uint64_t value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc{} || ptr != end) {
    throw UsageError(std::string(field) + ": " + std::string(what) + ": expected a non-negative integer, found '" +
                     std::string(text) + "' in '" + std::string(whole) + "'\nhint: the form is ROWSxCOLS:SEED, e.g. 49x49:7");
  }
  return value;
}

}  // namespace

Terrain generateTerrain(const TerrainSpec& spec) {
  if (spec.rows <= 0 || spec.cols <= 0) {
    throw UsageError("terrain: size: expected at least 1x1 cells, found " + std::to_string(spec.rows) + "x" +
                     std::to_string(spec.cols));
  }
  if (!(spec.obstacle_fraction >= 0.0 && spec.obstacle_fraction <= 0.9)) {
    throw UsageError("terrain: obstacle fraction: expected a value in [0, 0.9], found " +
                     std::to_string(spec.obstacle_fraction));
  }
  if (!(spec.resolution > 0.0)) {
    throw UsageError("terrain: resolution: expected a positive number, found " + std::to_string(spec.resolution));
  }
  const int cells = spec.rows * spec.cols;
  const int target = static_cast<int>(std::lround(spec.obstacle_fraction * cells));
  if (spec.robots < 0 || spec.robots > cells - target) {
    throw UsageError("terrain: robots: expected 0 to " + std::to_string(cells - target) + " (free cells), found " +
                     std::to_string(spec.robots));
  }

  Rng rng(spec.seed);
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(cells), 0);
  // Cells are tried in a random order; each is blocked unless that would split the free space.
  std::vector<CellId> order(static_cast<std::size_t>(cells));
  for (CellId i = 0; i < cells; ++i) order[static_cast<std::size_t>(i)] = i;
  rng.shuffle(std::span<CellId>(order));
  int placed = 0;
  for (std::size_t k = 0; k < order.size() && placed < target; ++k) {
    const CellId id = order[k];
    bool ok = locallySimple(blocked, spec.rows, spec.cols, id);
    if (!ok) {
      const CellGrid current(spec.rows, spec.cols, blocked);
      ok = staysConnected(current, CellGraph(current), id);
    }
    if (ok) {
      blocked[static_cast<std::size_t>(id)] = 1;
      ++placed;
    }
  }
  if (placed < target) {
    throw UsageError("terrain: could not place " + std::to_string(target) + " obstacles in " +
                     std::to_string(spec.rows) + "x" + std::to_string(spec.cols) +
                     " cells without splitting the free space; placed " + std::to_string(placed));
  }

  GridGeometry geometry;
  geometry.resolution = spec.resolution;
  Terrain terrain{CellGrid(spec.rows, spec.cols, std::move(blocked), geometry), {}};

  terrain.starts = drawStarts(terrain.grid, spec.robots, rng);
  return terrain;
}

std::vector<CellId> drawStarts(const CellGrid& grid, int robots, Rng& rng) {
  if (robots < 0 || robots > grid.freeCount()) {
    throw UsageError("robots: expected 0 to " + std::to_string(grid.freeCount()) + " (free cells), found " +
                     std::to_string(robots));
  }
  std::vector<CellId> free_cells;
  free_cells.reserve(static_cast<std::size_t>(grid.freeCount()));
  for (CellId id = 0; id < grid.size(); ++id) {
    if (grid.isFree(id)) free_cells.push_back(id);
  }
  // Partial Fisher-Yates: the first `robots` entries become the sample.
  std::vector<CellId> starts;
  for (std::size_t k = 0; k < static_cast<std::size_t>(robots); ++k) {
    const std::size_t j = k + static_cast<std::size_t>(rng.below(free_cells.size() - k));
    std::swap(free_cells[k], free_cells[j]);
    starts.push_back(free_cells[k]);
  }
  return starts;
}

TerrainSpec parseTerrainSpec(std::string_view text, std::string_view field) {
  const auto x = text.find('x');
  const auto colon = text.find(':');
  if (x == std::string_view::npos || colon == std::string_view::npos || colon < x) {
    throw UsageError(std::string(field) + ": expected ROWSxCOLS:SEED, found '" + std::string(text) + "'\nhint: e.g. 49x49:7");
  }
  TerrainSpec spec;
  const auto rows = parseUnsigned(field, text.substr(0, x), "rows", text);
  const auto cols = parseUnsigned(field, text.substr(x + 1, colon - x - 1), "cols", text);
  spec.seed = parseUnsigned(field, text.substr(colon + 1), "seed", text);
  constexpr std::uint64_t kMaxSide = 4096;
  if (rows == 0 || cols == 0 || rows > kMaxSide || cols > kMaxSide) {
    throw UsageError(std::string(field) + ": size: expected 1 to " + std::to_string(kMaxSide) + " cells a side, found " +
                     std::to_string(rows) + "x" + std::to_string(cols));
  }
  spec.rows = static_cast<int>(rows);
  spec.cols = static_cast<int>(cols);
  return spec;
}

std::uint64_t terrainChecksum(const CellGrid& grid, const std::vector<CellId>& starts) {
  Fnv1a h;
  h.u64(static_cast<std::uint64_t>(grid.rows()));
  h.u64(static_cast<std::uint64_t>(grid.cols()));
  for (std::uint8_t b : grid.blockedMask()) h.u64(b);
  for (CellId s : starts) h.u64(static_cast<std::uint64_t>(s));
  return h.value();
}

}  // namespace dodge::map
