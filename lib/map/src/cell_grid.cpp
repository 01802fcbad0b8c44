#include "dodge/map/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dodge::map {

std::string cellText(Cell c) {
  std::string text = "(";  // appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that when inlined
  text.append(std::to_string(c.row)).append(", ").append(std::to_string(c.col)).append(")");
  return text;
}

CellGrid::CellGrid(int rows, int cols, std::vector<std::uint8_t> blocked, GridGeometry geometry)
    : rows_(rows), cols_(cols), blocked_(std::move(blocked)), geometry_(geometry) {
  if (rows < 0 || cols < 0 || blocked_.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw std::invalid_argument("CellGrid: blocked mask does not have rows * cols entries");
  }
  for (auto& b : blocked_) b = b != 0 ? 1 : 0;
  free_count_ = static_cast<int>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{0}));
  if (geometry_.image_rows == 0) geometry_.image_rows = 2 * rows_;
}

CellGrid CellGrid::fromMiniCells(int mini_rows, int mini_cols, std::span<const std::uint8_t> obstacle,
                                 GridGeometry geometry) {
  if (obstacle.size() != static_cast<std::size_t>(mini_rows) * static_cast<std::size_t>(mini_cols)) {
    throw std::invalid_argument("CellGrid::fromMiniCells: mask does not have mini_rows * mini_cols entries");
  }
  const int rows = mini_rows / 2;
  const int cols = mini_cols / 2;
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      bool any = false;
      for (int dr = 0; dr < 2; ++dr) {
        for (int dc = 0; dc < 2; ++dc) {
          any = any || obstacle[static_cast<std::size_t>((2 * r + dr) * mini_cols + 2 * c + dc)] != 0;
        }
      }
      blocked[static_cast<std::size_t>(r * cols + c)] = any ? 1 : 0;
    }
  }
  geometry.image_rows = mini_rows;
  return CellGrid(rows, cols, std::move(blocked), geometry);
}

WorldPoint CellGrid::toWorld(double mini_row_centre, double mini_col_centre) const {
  const double res = geometry_.resolution;
  // Local frame of the image: x right from the lower-left corner, y up.
  const double lx = mini_col_centre * res;
  const double ly = (geometry_.image_rows - mini_row_centre) * res;
  const double c = std::cos(geometry_.origin_yaw);
  const double s = std::sin(geometry_.origin_yaw);
  return {geometry_.origin_x + c * lx - s * ly, geometry_.origin_y + s * lx + c * ly};
}

WorldPoint CellGrid::miniCellCentre(MiniCell m) const { return toWorld(m.row + 0.5, m.col + 0.5); }

WorldPoint CellGrid::cellCentre(Cell cell) const { return toWorld(2.0 * cell.row + 1.0, 2.0 * cell.col + 1.0); }

Cell CellGrid::cellAt(WorldPoint p) const {
  const double res = geometry_.resolution;
  const double dx = p.x - geometry_.origin_x;
  const double dy = p.y - geometry_.origin_y;
  const double c = std::cos(geometry_.origin_yaw);
  const double s = std::sin(geometry_.origin_yaw);
  const double lx = c * dx + s * dy;
  const double ly = -s * dx + c * dy;
  const double mini_col = lx / res;
  const double mini_row = geometry_.image_rows - ly / res;
  return {static_cast<int>(std::floor(mini_row / 2.0)), static_cast<int>(std::floor(mini_col / 2.0))};
}

}  // namespace dodge::map
