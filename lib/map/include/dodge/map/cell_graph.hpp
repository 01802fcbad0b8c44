#pragma once
// The cell graph G = (V, E) of the paper (section II): free cells, edges between 4-neighbours.
// Geodesic distance ||(a, b)||_s is the BFS path length in this graph.

#include <array>
#include <span>
#include <vector>

#include "dodge/map/cell_grid.hpp"

namespace dodge::map {

inline constexpr int kUnreachable = -1;
inline constexpr CellId kNoCell = -1;

// 4-neighbour order used everywhere: up, right, down, left.
inline constexpr std::array<int, 4> kDRow{-1, 0, 1, 0};
inline constexpr std::array<int, 4> kDCol{0, 1, 0, -1};

class CellGraph {
 public:
  // Keeps a reference: the grid must outlive the graph.
  explicit CellGraph(const CellGrid& grid);

  const CellGrid& grid() const { return *grid_; }
  int size() const { return grid_->size(); }

  // Free 4-neighbours of a cell in up, right, down, left order; kNoCell where there is none.
  const std::array<CellId, 4>& neighbours(CellId id) const { return neighbours_[static_cast<std::size_t>(id)]; }

  // BFS distances from the nearest source to every cell (kUnreachable for blocked or
  // unreachable cells). With a non-empty `allowed` mask (size() flags), paths stay inside it.
  std::vector<int> distances(std::span<const CellId> sources, std::span<const std::uint8_t> allowed = {}) const;
  // Same, writing into `out` (resized to size()) and using `queue` as scratch: no allocation
  // once both have grown.
  void distances(std::span<const CellId> sources, std::span<const std::uint8_t> allowed, std::vector<int>& out,
                 std::vector<CellId>& queue) const;

  // Labels the 4-connected components of the free cells inside `allowed` (all free cells when
  // empty): label per cell, -1 outside. Returns the number of components.
  int components(std::span<const std::uint8_t> allowed, std::vector<int>& label) const;

  // True when the cells form one 4-connected component of free cells (empty: false).
  bool isConnected(std::span<const CellId> cells) const;
  // True when all free cells of the grid form one component.
  bool freeSpaceConnected() const;

 private:
  const CellGrid* grid_;
  std::vector<std::array<CellId, 4>> neighbours_;
};

}  // namespace dodge::map
