#include "dodge/map/reachable.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "dodge/map/cell_graph.hpp"

namespace dodge::map {
namespace {

CellGrid withFree(const CellGrid& grid, const std::vector<std::uint8_t>& keep) {
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(grid.size()), 1);
  for (CellId c = 0; c < grid.size(); ++c) blocked[static_cast<std::size_t>(c)] = grid.isFree(c) && keep[static_cast<std::size_t>(c)] ? 0 : 1;
  return CellGrid(grid.rows(), grid.cols(), std::move(blocked), grid.geometry());
}

}  // namespace

ReachableArea reachableArea(const CellGrid& grid, std::span<const CellId> starts) {
  for (const CellId s : starts) {
    if (s < 0 || s >= grid.size()) throw std::invalid_argument("reachableArea: start " + std::to_string(s) + " is off the grid");
  }
  const CellGraph graph(grid);
  const std::vector<int> d = graph.distances(starts);
  std::vector<std::uint8_t> reached(static_cast<std::size_t>(grid.size()), 0);
  std::vector<std::uint8_t> left(static_cast<std::size_t>(grid.size()), 0);
  ReachableArea out;
  for (CellId c = 0; c < grid.size(); ++c) {
    if (!grid.isFree(c)) continue;
    const bool r = d[static_cast<std::size_t>(c)] != kUnreachable;
    reached[static_cast<std::size_t>(c)] = r ? 1 : 0;
    left[static_cast<std::size_t>(c)] = r ? 0 : 1;
    if (!r) out.unreachable.push_back(c);
  }
  out.grid = withFree(grid, reached);
  if (out.unreachable.empty()) return out;
  std::vector<int> label;
  const int count = graph.components(left, label);
  out.regions.assign(static_cast<std::size_t>(count), FreeRegion{0, {grid.rows(), grid.cols()}, {-1, -1}});
  for (const CellId c : out.unreachable) {
    FreeRegion& r = out.regions[static_cast<std::size_t>(label[static_cast<std::size_t>(c)])];
    const Cell at = grid.cell(c);
    ++r.cells;
    r.first = {std::min(r.first.row, at.row), std::min(r.first.col, at.col)};
    r.last = {std::max(r.last.row, at.row), std::max(r.last.col, at.col)};
  }
  std::stable_sort(out.regions.begin(), out.regions.end(), [](const FreeRegion& a, const FreeRegion& b) {
    return a.cells != b.cells ? a.cells > b.cells : a.first < b.first;
  });
  return out;
}

CellGrid largestFreeRegion(const CellGrid& grid) {
  const CellGraph graph(grid);
  std::vector<int> label;
  const int count = graph.components({}, label);
  if (count <= 1) return grid;
  std::vector<int> size(static_cast<std::size_t>(count), 0);
  for (CellId c = 0; c < grid.size(); ++c) {
    if (label[static_cast<std::size_t>(c)] >= 0) ++size[static_cast<std::size_t>(label[static_cast<std::size_t>(c)])];
  }
  // Labels are given in cell order, so the first of equal sizes holds the lowest cell id.
  const int best = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(grid.size()), 0);
  for (CellId c = 0; c < grid.size(); ++c) keep[static_cast<std::size_t>(c)] = label[static_cast<std::size_t>(c)] == best ? 1 : 0;
  return withFree(grid, keep);
}

}  // namespace dodge::map
