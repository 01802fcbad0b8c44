#include "dodge/map/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "dodge/core/error.hpp"

namespace dodge::map {
namespace {

std::string metres(double v) {
  std::ostringstream out;
  out << v << " m";
  return out.str();
}

// Blocked where an obstacle pixel's centre lies within `r` pixels of this one's centre: per row
// the distance to the nearest obstacle in that row, then the nearest over the rows within r.
std::vector<std::uint8_t> inflate(const MiniCellMask& in, double r) {
  const int rows = in.rows, cols = in.cols;
  // A reach beyond the map's extent blocks nothing more; capped, the cast cannot overflow for a
  // radius of absurdly many pixels (a map YAML with a resolution near 0).
  const int reach = static_cast<int>(std::floor(std::min(r, static_cast<double>(rows) + cols)));
  const int far = std::numeric_limits<int>::max() / 4;
  std::vector<int> along(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), far);
  for (int y = 0; y < rows; ++y) {
    int* row = &along[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols)];
    const std::uint8_t* obs = &in.obstacle[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols)];
    int last = -far;
    for (int x = 0; x < cols; ++x) {
      if (obs[x] != 0) last = x;
      row[x] = x - last;
    }
    last = far + cols;
    for (int x = cols - 1; x >= 0; --x) {
      if (obs[x] != 0) last = x;
      row[x] = std::min(row[x], last - x);
    }
  }
  const double r2 = r * r + 1e-9;
  std::vector<std::uint8_t> out(in.obstacle.size(), 0);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      bool blocked = false;
      for (int dy = -reach; dy <= reach && !blocked; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= rows) continue;
        const double dx = along[static_cast<std::size_t>(yy) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(x)];
        blocked = dx * dx + static_cast<double>(dy) * dy <= r2;
      }
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(x)] = blocked ? 1 : 0;
    }
  }
  return out;
}

}  // namespace

MiniCellMask applyFootprint(const MiniCellMask& in, const Footprint& f, const std::string& source) {
  const double res = in.geometry.resolution;
  if (!std::isfinite(f.tool_width) || f.tool_width < 0.0) {
    throw UsageError(source + ": tool width: expected a positive number of metres, found " + metres(f.tool_width));
  }
  if (!std::isfinite(f.radius) || f.radius < 0.0) {
    throw UsageError(source + ": robot radius: expected 0 or more metres, found " + metres(f.radius));
  }
  if (f.tool_width > 0.0 && f.tool_width < res * (1.0 - 1e-9)) {
    throw UsageError(source + ": tool width: expected at least the map's resolution, " + metres(res) + ", found " +
                     metres(f.tool_width) + "\nhint: a mini-cell cannot be smaller than a pixel");
  }
  MiniCellMask inflated = in;
  if (f.radius > 0.0) inflated.obstacle = inflate(in, f.radius / res);
  if (f.tool_width <= 0.0) return inflated;

  const double scale = f.tool_width / res;  // pixels per new mini-cell
  MiniCellMask out;
  out.cols = static_cast<int>(std::floor(in.cols / scale + 1e-9));
  out.rows = static_cast<int>(std::floor(in.rows / scale + 1e-9));
  if (out.rows < 2 || out.cols < 2) {
    throw UsageError(source + ": tool width: " + metres(f.tool_width) + " leaves " + std::to_string(out.rows) + " x " +
                     std::to_string(out.cols) + " mini-cells of a " + metres(in.rows * res) + " x " + metres(in.cols * res) +
                     " map; expected at least 2 x 2 (one cell)");
  }
  out.geometry = in.geometry;
  out.geometry.resolution = f.tool_width;
  out.geometry.image_rows = out.rows;
  out.obstacle.assign(static_cast<std::size_t>(out.rows) * static_cast<std::size_t>(out.cols), 0);
  const auto first = [](double v) { return static_cast<int>(std::floor(v + 1e-9)); };
  const auto end = [](double v) { return static_cast<int>(std::ceil(v - 1e-9)); };
  for (int i = 0; i < out.rows; ++i) {
    // Counted from the bottom, where the origin is: new row i covers pixel rows q0..q1 - 1 from it.
    const int b = out.rows - 1 - i;
    const int q0 = first(b * scale), q1 = std::min(end((b + 1) * scale), in.rows);
    for (int j = 0; j < out.cols; ++j) {
      const int x0 = first(j * scale), x1 = std::min(end((j + 1) * scale), in.cols);
      bool blocked = false;
      for (int q = q0; q < q1 && !blocked; ++q) {
        const std::uint8_t* row = &inflated.obstacle[static_cast<std::size_t>(in.rows - 1 - q) * static_cast<std::size_t>(in.cols)];
        for (int x = x0; x < x1 && !blocked; ++x) blocked = row[x] != 0;
      }
      out.obstacle[static_cast<std::size_t>(i) * static_cast<std::size_t>(out.cols) + static_cast<std::size_t>(j)] = blocked ? 1 : 0;
    }
  }
  return out;
}

MiniCellMask miniCellsOf(const CellGrid& grid) {
  MiniCellMask m;
  // An odd last image row the grid left out comes back as obstacles, so the origin (the image's
  // lower-left corner) keeps its meaning.
  m.rows = std::max(grid.geometry().image_rows, grid.miniRows());
  m.cols = grid.miniCols();
  m.geometry = grid.geometry();
  m.geometry.image_rows = m.rows;
  m.obstacle.assign(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols), 1);
  for (int r = 0; r < grid.miniRows(); ++r) {
    for (int c = 0; c < m.cols; ++c) {
      m.obstacle[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(c)] =
          grid.blocked(grid.id({r / 2, c / 2})) ? 1 : 0;
    }
  }
  return m;
}

}  // namespace dodge::map
