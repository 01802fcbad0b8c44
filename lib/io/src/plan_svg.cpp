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

  const PlanRecord& r_;
  const map::CellGrid& g_;
  // Cells of 2 * mini pixels; big maps get smaller cells so the picture stays near 1000 px.
  const double mini_;
  const double cell_;
  const double header_ = 28.0;
  const double width_;
  const double height_;
  std::vector<int> holders_;  // subareas holding each cell
  std::vector<int> owner_;    // the first of them, -1 for none
  std::ostringstream svg_;
};

PlanPicture::PlanPicture(const PlanRecord& r)
    : r_(r),
      g_(*r.grid),
      mini_(std::clamp(500.0 / std::max(1, std::max(g_.rows(), g_.cols())), 2.0, 16.0)),
      cell_(2.0 * mini_),
      width_(g_.cols() * cell_),
      height_(g_.rows() * cell_ + header_),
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
  svg_ << "<g transform=\"translate(0," << header_ << ")\">\n<g shape-rendering=\"crispEdges\">\n";
  drawCells();
  svg_ << "</g>\n";
  drawRoutes();
  drawStarts();
  svg_ << "</g>\n</svg>\n";
  return svg_.str();
}

void PlanPicture::drawHeading() {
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

void PlanPicture::drawCells() {
  for (map::CellId id = 0; id < g_.size(); ++id) {
    const map::Cell c = g_.cell(id);
    std::string fill;
    if (std::binary_search(r_.unreachable.begin(), r_.unreachable.end(), id)) {
      fill = "#f2c48d";  // free on the map, but no robot can reach it
    } else if (g_.blocked(id)) {
      fill = "#404040";
    } else if (owner_[static_cast<std::size_t>(id)] >= 0) {
      fill = robotColour(owner_[static_cast<std::size_t>(id)]);
    } else {
      fill = "white";
    }
    svg_ << "<rect x=\"" << c.col * cell_ << "\" y=\"" << c.row * cell_ << "\" width=\"" << cell_ << "\" height=\"" << cell_
         << "\" fill=\"" << fill << "\"/>";
    if (holders_[static_cast<std::size_t>(id)] > 1) {
      svg_ << "<rect x=\"" << c.col * cell_ << "\" y=\"" << c.row * cell_ << "\" width=\"" << cell_ << "\" height=\"" << cell_
           << "\" fill=\"url(#overlap)\"/>";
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
    for (const auto& w : wps) svg_ << (w.col + 0.5) * mini_ << ',' << (w.row + 0.5) * mini_ << ' ';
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
