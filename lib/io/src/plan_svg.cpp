#include "dodge/io/plan_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

namespace dodge::io {
namespace {

std::string hsl(double hue, double sat, double light) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "hsl(%.0f,%.0f%%,%.0f%%)", hue, sat * 100.0, light * 100.0);
  return buf;
}

std::string escapeXml(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

// One picture being drawn: the plan, its scale and who holds each cell.
class PlanPicture {
 public:
  explicit PlanPicture(const PlanRecord& r);

  std::string draw();

 private:
  void drawHeading();
  void drawCells();
  void drawRoutes();
  void drawStarts();

  void drawScaleBar();
  void drawLegend();

  // The cells shown: the free and unreachable ones with a margin of 2 cells, so that a building
  // on a mostly unknown map fills the picture.
  struct Crop {
    int r0 = 0, c0 = 0, rows = 0, cols = 0;
  };
  static Crop cropOf(const PlanRecord& r);

  const PlanRecord& r_;
  const map::CellGrid& g_;
  const Crop crop_;
  // Cells of 2 * mini pixels; big maps get smaller cells so the picture stays near 1000 px.
  const double mini_;
  const double cell_;
  const double header_ = 28.0;
  const double footer_;
  const double width_;
  const double height_;
  std::vector<int> holders_;  // subareas holding each cell
  std::vector<int> owner_;    // the first of them, -1 for none
  std::ostringstream svg_;
};

PlanPicture::Crop PlanPicture::cropOf(const PlanRecord& r) {
  const map::CellGrid& g = *r.grid;
  int r0 = g.rows(), c0 = g.cols(), r1 = -1, c1 = -1;
  const auto take = [&](map::CellId id) {
    const map::Cell c = g.cell(id);
    r0 = std::min(r0, c.row), c0 = std::min(c0, c.col), r1 = std::max(r1, c.row), c1 = std::max(c1, c.col);
  };
  for (map::CellId id = 0; id < g.size(); ++id) {
    if (g.isFree(id)) take(id);
  }
  for (const map::CellId id : r.unreachable) take(id);
  if (r1 < 0) return {0, 0, g.rows(), g.cols()};
  constexpr int kMargin = 2;
  r0 = std::max(0, r0 - kMargin), c0 = std::max(0, c0 - kMargin);
  r1 = std::min(g.rows() - 1, r1 + kMargin), c1 = std::min(g.cols() - 1, c1 + kMargin);
  return {r0, c0, r1 - r0 + 1, c1 - c0 + 1};
}

PlanPicture::PlanPicture(const PlanRecord& r)
    : r_(r),
      g_(*r.grid),
      crop_(cropOf(r)),
      mini_(std::clamp(500.0 / std::max(1, std::max(crop_.rows, crop_.cols)), 2.0, 16.0)),
      cell_(2.0 * mini_),
      footer_(26.0 + 18.0 * static_cast<double>((r.legend.size() + 2) / 3)),
      width_(std::max(crop_.cols * cell_, 240.0)),
      height_(crop_.rows * cell_ + header_ + footer_),
      holders_(static_cast<std::size_t>(g_.size()), 0),
      owner_(static_cast<std::size_t>(g_.size()), -1) {
  for (std::size_t k = 0; k < r_.partition.subareas.size(); ++k) {
    for (map::CellId id : r_.partition.subareas[k].cells) {
      ++holders_[static_cast<std::size_t>(id)];
      if (owner_[static_cast<std::size_t>(id)] < 0) owner_[static_cast<std::size_t>(id)] = static_cast<int>(k);
    }
  }
  svg_.setf(std::ios::fixed);
  svg_.precision(1);
}

std::string PlanPicture::draw() {
  svg_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_
       << "\" viewBox=\"0 0 " << width_ << ' ' << height_ << "\" font-family=\"sans-serif\">\n";
  svg_ << "<defs><pattern id=\"overlap\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\">"
          "<path d=\"M0,6 L6,0 M0,0 L6,6\" stroke=\"#d62728\" stroke-width=\"1.2\"/></pattern></defs>\n";
  svg_ << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  drawHeading();
  drawScaleBar();
  drawLegend();
  svg_ << "<g transform=\"translate(" << -crop_.c0 * cell_ << "," << header_ - crop_.r0 * cell_
       << ")\">\n<g shape-rendering=\"crispEdges\">\n";
  drawCells();
  svg_ << "</g>\n";
  drawRoutes();
  drawStarts();
  svg_ << "</g>\n</svg>\n";
  return svg_.str();
}

void PlanPicture::drawHeading() {
  if (!r_.title.empty()) {
    svg_ << "<text x=\"4\" y=\"19\" font-size=\"15\">" << escapeXml(r_.title) << "</text>\n";
    return;
  }
  const auto& m = r_.metrics;
  char title[256];
  std::snprintf(title, sizeof title, "%s: %d robots, ratio %.3f, overlap %.2f%%, %s", r_.planner.c_str(), m.robots,
                m.ratio, 100.0 * m.overlap_rate, m.full_coverage ? "full coverage" : "INCOMPLETE");
  std::string heading = title;
  if (!r_.unreachable.empty()) heading += ", " + std::to_string(r_.unreachable.size()) + " free cells unreachable (orange)";
  // A plan that was not timed here (the monitor's report) has no time to show.
  if (m.plan_seconds > 0.0) {
    std::snprintf(title, sizeof title, ", %.3f s", m.plan_seconds);
    heading += title;
  }
  svg_ << "<text x=\"4\" y=\"19\" font-size=\"15\">" << escapeXml(heading) << "</text>\n";
}

// Three entries to a row under the scale bar: a swatch of the fill and its label.
void PlanPicture::drawLegend() {
  const double column = width_ / 3.0;
  for (std::size_t k = 0; k < r_.legend.size(); ++k) {
    const double x = 8.0 + column * static_cast<double>(k % 3);
    const double y = height_ - footer_ + 30.0 + 18.0 * static_cast<double>(k / 3);
    svg_ << "<rect x=\"" << x << "\" y=\"" << y - 10.0 << "\" width=\"12\" height=\"12\" fill=\"" << r_.legend[k].first
         << "\" stroke=\"#202020\" stroke-width=\"0.5\"/><text x=\"" << x + 16.0 << "\" y=\"" << y << "\" font-size=\"11\">"
         << escapeXml(r_.legend[k].second) << "</text>\n";
  }
}

// A bar of a round length near a quarter of the picture's width, in metres of the map.
void PlanPicture::drawScaleBar() {
  const double cell_m = 2.0 * g_.geometry().resolution;
  const double shown_m = crop_.cols * cell_m;
  double bar_m = 0.001;
  for (const double step : {1.0, 2.0, 5.0}) {
    for (double decade = 0.001; decade <= 1e6; decade *= 10.0) {
      if (step * decade <= shown_m / 4.0) bar_m = std::max(bar_m, step * decade);
    }
  }
  const double px = bar_m / cell_m * cell_;
  const double y = height_ - footer_ + 13.0;
  char label[64];
  std::snprintf(label, sizeof label, "%g m", bar_m);
  svg_ << "<g><line x1=\"8\" y1=\"" << y << "\" x2=\"" << 8.0 + px << "\" y2=\"" << y
       << "\" stroke=\"black\" stroke-width=\"3\"/><text x=\"" << 14.0 + px << "\" y=\"" << y + 4.0 << "\" font-size=\"12\">" << label
       << "</text></g>\n";
}

// One rect per run of cells of one fill along a row (and one hatch per run of shared cells), so
// that a 300 x 150 cell plan stays a file a browser opens at once.
void PlanPicture::drawCells() {
  const auto fillOf = [&](map::CellId id) -> std::string {
    if (std::binary_search(r_.alarm.begin(), r_.alarm.end(), id)) return "#e31a1c";  // nobody drove it
    if (std::binary_search(r_.unreachable.begin(), r_.unreachable.end(), id)) return "#f2c48d";  // free, but no robot reaches it
    if (g_.blocked(id)) return "#404040";
    if (owner_[static_cast<std::size_t>(id)] >= 0) return robotColour(owner_[static_cast<std::size_t>(id)]);
    return "white";
  };
  const auto rect = [&](int row, int col, int run, const std::string& fill) {
    svg_ << "<rect x=\"" << col * cell_ << "\" y=\"" << row * cell_ << "\" width=\"" << run * cell_ << "\" height=\"" << cell_
         << "\" fill=\"" << fill << "\"/>";
  };
  for (int row = crop_.r0; row < crop_.r0 + crop_.rows; ++row) {
    const int end = crop_.c0 + crop_.cols;
    for (int col = crop_.c0; col < end;) {
      const std::string fill = fillOf(g_.id({row, col}));
      int run = 1;
      while (col + run < end && fillOf(g_.id({row, col + run})) == fill) ++run;
      rect(row, col, run, fill);
      col += run;
    }
    for (int col = crop_.c0; col < end;) {
      if (holders_[static_cast<std::size_t>(g_.id({row, col}))] <= 1) {
        ++col;
        continue;
      }
      int run = 1;
      while (col + run < end && holders_[static_cast<std::size_t>(g_.id({row, col + run}))] > 1) ++run;
      rect(row, col, run, "url(#overlap)");
      col += run;
    }
    for (const map::CellId id : r_.outlined) {
      const map::Cell c = g_.cell(id);
      if (c.row != row || c.col < crop_.c0 || c.col >= end) continue;
      svg_ << "<rect x=\"" << c.col * cell_ + 0.5 << "\" y=\"" << c.row * cell_ + 0.5 << "\" width=\"" << cell_ - 1.0
           << "\" height=\"" << cell_ - 1.0 << "\" fill=\"none\" stroke=\"#202020\" stroke-width=\"1\" stroke-dasharray=\"2,2\"/>";
    }
    svg_ << '\n';
  }
}

void PlanPicture::drawRoutes() {
  for (std::size_t k = 0; k < r_.routes.size(); ++k) {
    const auto& wps = r_.routes[k].route.waypoints;
    if (wps.empty()) continue;
    svg_ << "<polygon fill=\"none\" stroke=\"#202020\" stroke-opacity=\"0.55\" stroke-width=\"" << std::max(0.6, mini_ / 6.0)
         << "\" stroke-linejoin=\"round\" points=\"";
    // Only where the route turns: the points in between lie on the lines drawn.
    for (std::size_t i = 0; i < wps.size(); ++i) {
      if (i > 0 && i + 1 < wps.size()) {
        const auto& a = wps[i - 1];
        const auto& b = wps[i + 1];
        if (wps[i].row - a.row == b.row - wps[i].row && wps[i].col - a.col == b.col - wps[i].col) continue;
      }
      svg_ << (wps[i].col + 0.5) * mini_ << ',' << (wps[i].row + 0.5) * mini_ << ' ';
    }
    svg_ << "\"/>\n";
  }
}

void PlanPicture::drawStarts() {
  for (std::size_t k = 0; k < r_.starts.size(); ++k) {
    const map::Cell s = g_.cell(r_.starts[k]);
    const double cx = (s.col + 0.5) * cell_;
    const double cy = (s.row + 0.5) * cell_;
    svg_ << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << std::max(3.0, cell_ * 0.45)
         << "\" fill=\"black\"/><text x=\"" << cx << "\" y=\"" << cy + std::max(3.0, cell_ * 0.45) * 0.4
         << "\" font-size=\"" << std::max(5.0, cell_ * 0.6) << "\" fill=\"white\" text-anchor=\"middle\">"
         << (k < r_.robot_ids.size() ? r_.robot_ids[k] : static_cast<int>(k)) << "</text>\n";
  }
}

}  // namespace

std::string robotColour(int k) {
  static constexpr std::array<const char*, 20> kPalette{
      "#8dd3c7", "#fdb462", "#bebada", "#fb8072", "#80b1d3", "#b3de69", "#fccde5", "#ffffb3", "#bc80bd", "#ccebc5",
      "#ffed6f", "#a6cee3", "#fb9a99", "#cab2d6", "#b2df8a", "#fdbf6f", "#d9d9d9", "#66c2a5", "#e5c494", "#9ecae1"};
  if (k >= 0 && k < static_cast<int>(kPalette.size())) return kPalette[static_cast<std::size_t>(k)];
  return hsl(std::fmod(k * 137.508, 360.0), 0.55, 0.75);
}

std::string planToSvg(const PlanRecord& r) { return PlanPicture(r).draw(); }

}  // namespace dodge::io
