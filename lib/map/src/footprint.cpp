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

// Where a grid of tool-width mini-cells starts, in whole pixels right of and above the image's
// lower-left corner.
struct Phase {
  int x = 0;
  int y = 0;
};

// Resamples an inflated pixel mask to mini-cells of `scale` pixels, a mini-cell free only when
// every pixel it overlaps is free (a summed-area table answers that in constant time), and
// chooses where the grid starts: walls and racks a few pixels off the grid's lines can block a
// whole extra row of cells and close an aisle, so of the placements within one cell (2 x 2
// mini-cells) the one whose largest 4-connected region of free cells is largest wins (then the
// most free cells, then the lowest offsets, so an aligned map keeps its placement).
class Resampler {
 public:
  Resampler(const MiniCellMask& in, double scale) : in_(in), scale_(scale), sat_(static_cast<std::size_t>(in.rows + 1) * static_cast<std::size_t>(in.cols + 1), 0) {
    // sat_ over pixel rows counted from the bottom: sat(q, x) = obstacles in rows < q, cols < x.
    const std::size_t w = static_cast<std::size_t>(in.cols) + 1;
    for (int q = 0; q < in.rows; ++q) {
      const std::uint8_t* row = &in.obstacle[static_cast<std::size_t>(in.rows - 1 - q) * static_cast<std::size_t>(in.cols)];
      int run = 0;
      for (int x = 0; x < in.cols; ++x) {
        run += row[x] != 0 ? 1 : 0;
        sat_[(static_cast<std::size_t>(q) + 1) * w + static_cast<std::size_t>(x) + 1] = sat_[static_cast<std::size_t>(q) * w + static_cast<std::size_t>(x) + 1] + run;
      }
    }
  }

  MiniCellMask resample(Phase p) const {
    MiniCellMask out;
    out.cols = static_cast<int>(std::floor((in_.cols - p.x) / scale_ + 1e-9));
    out.rows = static_cast<int>(std::floor((in_.rows - p.y) / scale_ + 1e-9));
    out.obstacle.assign(static_cast<std::size_t>(std::max(out.rows, 0)) * static_cast<std::size_t>(std::max(out.cols, 0)), 0);
    for (int i = 0; i < out.rows; ++i) {
      // Counted from the bottom, where the origin is: new row i covers pixel rows q0..q1 - 1 from it.
      const int b = out.rows - 1 - i;
      const int q0 = p.y + first(b * scale_), q1 = std::min(p.y + end((b + 1) * scale_), in_.rows);
      for (int j = 0; j < out.cols; ++j) {
        const int x0 = p.x + first(j * scale_), x1 = std::min(p.x + end((j + 1) * scale_), in_.cols);
        out.obstacle[static_cast<std::size_t>(i) * static_cast<std::size_t>(out.cols) + static_cast<std::size_t>(j)] =
            obstacles(q0, q1, x0, x1) > 0 ? 1 : 0;
      }
    }
    return out;
  }

  Phase bestPhase() const {
    const int span = end(2.0 * scale_);  // pixels per cell
    Phase best;
    long best_region = -1, best_free = -1;
    for (int y = 0; y < span && y < in_.rows; ++y) {
      for (int x = 0; x < span && x < in_.cols; ++x) {
        const MiniCellMask m = resample({x, y});
        if (m.rows < 2 || m.cols < 2) continue;
        long free = 0;
        const long region = largestRegion(m, free);
        if (region > best_region || (region == best_region && free > best_free)) {
          best = {x, y};
          best_region = region;
          best_free = free;
        }
      }
    }
    return best;
  }

 private:
  static int first(double v) { return static_cast<int>(std::floor(v + 1e-9)); }
  static int end(double v) { return static_cast<int>(std::ceil(v - 1e-9)); }

  int obstacles(int q0, int q1, int x0, int x1) const {
    const std::size_t w = static_cast<std::size_t>(in_.cols) + 1;
    const auto at = [&](int q, int x) { return sat_[static_cast<std::size_t>(q) * w + static_cast<std::size_t>(x)]; };
    return at(q1, x1) - at(q0, x1) - at(q1, x0) + at(q0, x0);
  }

  // Cells as CellGrid pairs mini-cells (from the top row and the left column, an odd last row or
  // column dropped): the largest 4-connected region of free cells, and all free cells in `free`.
  long largestRegion(const MiniCellMask& m, long& free) const {
    const int rows = m.rows / 2, cols = m.cols / 2;
    cell_free_.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
    free = 0;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        bool ok = true;
        for (int dr = 0; dr < 2; ++dr) {
          for (int dc = 0; dc < 2; ++dc) {
            ok = ok && m.obstacle[static_cast<std::size_t>(2 * r + dr) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(2 * c + dc)] == 0;
          }
        }
        cell_free_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)] = ok ? 1 : 0;
        free += ok ? 1 : 0;
      }
    }
    long best = 0;
    for (std::size_t k = 0; k < cell_free_.size(); ++k) {
      if (cell_free_[k] != 1) continue;
      long size = 0;
      queue_.assign(1, static_cast<int>(k));
      cell_free_[k] = 2;
      for (std::size_t q = 0; q < queue_.size(); ++q) {
        ++size;
        const int r = queue_[q] / cols, c = queue_[q] % cols;
        const int nbs[4][2] = {{r - 1, c}, {r + 1, c}, {r, c - 1}, {r, c + 1}};
        for (const auto& nb : nbs) {
          if (nb[0] < 0 || nb[0] >= rows || nb[1] < 0 || nb[1] >= cols) continue;
          const std::size_t id = static_cast<std::size_t>(nb[0]) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(nb[1]);
          if (cell_free_[id] != 1) continue;
          cell_free_[id] = 2;
          queue_.push_back(static_cast<int>(id));
        }
      }
      best = std::max(best, size);
    }
    return best;
  }

  const MiniCellMask& in_;
  double scale_;
  std::vector<int> sat_;
  mutable std::vector<std::uint8_t> cell_free_;
  mutable std::vector<int> queue_;
};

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
  if (static_cast<int>(std::floor(in.cols / scale + 1e-9)) < 2 || static_cast<int>(std::floor(in.rows / scale + 1e-9)) < 2) {
    throw UsageError(source + ": tool width: " + metres(f.tool_width) + " leaves " +
                     std::to_string(static_cast<int>(std::floor(in.rows / scale + 1e-9))) + " x " +
                     std::to_string(static_cast<int>(std::floor(in.cols / scale + 1e-9))) + " mini-cells of a " +
                     metres(in.rows * res) + " x " + metres(in.cols * res) + " map; expected at least 2 x 2 (one cell)");
  }
  const Resampler resampler(inflated, scale);
  const Phase phase = resampler.bestPhase();
  MiniCellMask out = resampler.resample(phase);
  out.geometry = in.geometry;
  out.geometry.resolution = f.tool_width;
  out.geometry.image_rows = out.rows;
  // The grid starts phase.x, phase.y pixels right of and above the image's lower-left corner.
  const double c = std::cos(in.geometry.origin_yaw), s = std::sin(in.geometry.origin_yaw);
  out.geometry.origin_x += (c * phase.x - s * phase.y) * res;
  out.geometry.origin_y += (s * phase.x + c * phase.y) * res;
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
