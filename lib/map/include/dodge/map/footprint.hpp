#pragma once
// A robot's size on the map. An occupancy grid from SLAM has pixels of 3-5 cm; a robot covers a
// strip of its tool width per pass and its body needs clearance. With a footprint the mini-cell
// mask (a pixel per mini-cell) is first inflated by the robot's radius, as a navigation stack's
// inflation layer does (a pixel is blocked when an obstacle or unknown pixel lies within the
// radius of its centre), then resampled so that one mini-cell is one tool width: a resampled
// mini-cell is free only when every pixel it overlaps is free after inflation, so the robot's
// centre may stand anywhere in it. The resampled grid starts a whole number of pixels right of
// and above the image's lower-left corner (less than a cell), where its largest 4-connected
// region of free cells is largest (ties: more free cells, then the smaller offsets, so an aligned
// map keeps its corner); its origin moves by as much. Strips at the edges narrower than a tool
// width are dropped.

#include <cstdint>
#include <string>
#include <vector>

#include "dodge/map/cell_grid.hpp"

namespace dodge::map {

struct Footprint {
  double tool_width = 0.0;  // metres covered per pass, the new mini-cell size; 0: keep the pixels
  double radius = 0.0;      // metres from the robot's centre to its farthest point; 0: no inflation
  bool any() const { return tool_width > 0.0 || radius > 0.0; }
};

struct MiniCellMask {
  int rows = 0;                        // mini-cell rows, row 0 at the top
  int cols = 0;
  std::vector<std::uint8_t> obstacle;  // rows * cols, non-zero: obstacle or unknown
  GridGeometry geometry;               // resolution: metres per mini-cell; image_rows: rows
};

// Inflates by footprint.radius, then resamples to footprint.tool_width (either may be 0).
// Throws dodge::UsageError naming `source` when the tool width is below the map's resolution,
// a value is negative or not finite, or the result has fewer than 2 x 2 mini-cells.
MiniCellMask applyFootprint(const MiniCellMask& in, const Footprint& footprint, const std::string& source);

// The mini-cell mask of a grid: each cell's four mini-cells as its flag.
MiniCellMask miniCellsOf(const CellGrid& grid);

}  // namespace dodge::map
