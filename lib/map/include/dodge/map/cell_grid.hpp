#pragma once
// The planning grid. A map is a grid of mini-cells (pixels of an occupancy map); Spanning Tree
// Coverage works on cells of 2x2 mini-cells, and a cell is blocked when any of its mini-cells is
// an obstacle or unknown (the paper, section II, assumes obstacles fill whole cells).
// Rows run top to bottom as in the map image; world coordinates follow the ROS map_server
// convention (origin = world pose of the image's lower-left corner, y up).

#include <compare>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace dodge::map {

// Index of a cell: row * cols + col.
using CellId = int;

struct Cell {
  int row = 0;
  int col = 0;
  auto operator<=>(const Cell&) const = default;
};

// "(row, col)", as messages name a cell.
std::string cellText(Cell c);

struct MiniCell {
  int row = 0;
  int col = 0;
  auto operator<=>(const MiniCell&) const = default;
};

struct WorldPoint {
  double x = 0.0;
  double y = 0.0;
};

// Where the grid lies in the world (ROS map YAML: resolution, origin, image height).
struct GridGeometry {
  double resolution = 1.0;  // metres per mini-cell
  double origin_x = 0.0;    // world pose of the image's lower-left corner
  double origin_y = 0.0;
  double origin_yaw = 0.0;  // radians, rotation of the image about that corner
  int image_rows = 0;       // mini-cell rows of the source image; 0 means 2 * cell rows
};

class CellGrid {
 public:
  CellGrid() = default;
  // blocked: rows * cols flags, row-major, non-zero = blocked.
  CellGrid(int rows, int cols, std::vector<std::uint8_t> blocked, GridGeometry geometry = {});

  // Builds cells from a mini-cell occupancy grid (non-zero = obstacle or unknown). An odd last
  // mini-cell row or column cannot form a whole cell and is left out.
  static CellGrid fromMiniCells(int mini_rows, int mini_cols, std::span<const std::uint8_t> obstacle,
                                GridGeometry geometry);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int size() const { return rows_ * cols_; }
  int freeCount() const { return free_count_; }

  bool inside(Cell c) const { return c.row >= 0 && c.row < rows_ && c.col >= 0 && c.col < cols_; }
  CellId id(Cell c) const { return c.row * cols_ + c.col; }
  Cell cell(CellId id) const { return {id / cols_, id % cols_}; }
  bool blocked(CellId id) const { return blocked_[static_cast<std::size_t>(id)] != 0; }
  bool isFree(CellId id) const { return blocked_[static_cast<std::size_t>(id)] == 0; }
  std::span<const std::uint8_t> blockedMask() const { return blocked_; }

  const GridGeometry& geometry() const { return geometry_; }
  int miniRows() const { return 2 * rows_; }
  int miniCols() const { return 2 * cols_; }
  // World coordinates of a mini-cell's centre.
  WorldPoint miniCellCentre(MiniCell m) const;
  // World coordinates of a cell's centre (the shared corner of its four mini-cells).
  WorldPoint cellCentre(Cell c) const;
  // The cell holding a world point, or a cell outside the grid if the point is off the map.
  Cell cellAt(WorldPoint p) const;

 private:
  WorldPoint toWorld(double mini_row_centre, double mini_col_centre) const;

  int rows_ = 0;
  int cols_ = 0;
  int free_count_ = 0;
  std::vector<std::uint8_t> blocked_;
  GridGeometry geometry_;
};

}  // namespace dodge::map
