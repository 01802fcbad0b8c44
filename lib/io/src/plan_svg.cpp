#include "dodge/io/plan_svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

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

}  // namespace

std::string robotColour(int k) {
  static constexpr std::array<const char*, 20> kPalette{
      "#8dd3c7", "#fdb462", "#bebada", "#fb8072", "#80b1d3", "#b3de69", "#fccde5", "#ffffb3", "#bc80bd", "#ccebc5",
      "#ffed6f", "#a6cee3", "#fb9a99", "#cab2d6", "#b2df8a", "#fdbf6f", "#d9d9d9", "#66c2a5", "#e5c494", "#9ecae1"};
  if (k >= 0 && k < static_cast<int>(kPalette.size())) return kPalette[static_cast<std::size_t>(k)];
  return hsl(std::fmod(k * 137.508, 360.0), 0.55, 0.75);
}

std::string planToSvg(const PlanRecord& r) {
  const map::CellGrid& g = *r.grid;
  // Cells of 2 * mini pixels; big maps get smaller cells so the picture stays near 1000 px.
  const int longest = std::max(g.rows(), g.cols());
  const double mini = std::clamp(500.0 / std::max(1, longest), 2.0, 16.0);
  const double cell = 2.0 * mini;
  const double header = 28.0;
  const double width = g.cols() * cell;
  const double height = g.rows() * cell + header;

  std::vector<int> holders(static_cast<std::size_t>(g.size()), 0);
  std::vector<int> owner(static_cast<std::size_t>(g.size()), -1);
  for (std::size_t k = 0; k < r.partition.subareas.size(); ++k) {
    for (map::CellId id : r.partition.subareas[k].cells) {
      ++holders[static_cast<std::size_t>(id)];
      if (owner[static_cast<std::size_t>(id)] < 0) owner[static_cast<std::size_t>(id)] = static_cast<int>(k);
    }
  }

  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << ' ' << height << "\" font-family=\"sans-serif\">\n";
  svg << "<defs><pattern id=\"overlap\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\">"
         "<path d=\"M0,6 L6,0 M0,0 L6,6\" stroke=\"#d62728\" stroke-width=\"1.2\"/></pattern></defs>\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const auto& m = r.metrics;
  char title[256];
  std::snprintf(title, sizeof title, "%s: %d robots, ratio %.3f, overlap %.2f%%, %s", r.planner.c_str(), m.robots,
                m.ratio, 100.0 * m.overlap_rate, m.full_coverage ? "full coverage" : "INCOMPLETE");
  std::string heading = title;
  // A plan that was not timed here (the monitor's report) has no time to show.
  if (m.plan_seconds > 0.0) {
    std::snprintf(title, sizeof title, ", %.3f s", m.plan_seconds);
    heading += title;
  }
  svg << "<text x=\"4\" y=\"19\" font-size=\"15\">" << escapeXml(heading) << "</text>\n";
  svg << "<g transform=\"translate(0," << header << ")\">\n<g shape-rendering=\"crispEdges\">\n";
  for (map::CellId id = 0; id < g.size(); ++id) {
    const map::Cell c = g.cell(id);
    std::string fill;
    if (g.blocked(id)) {
      fill = "#404040";
    } else if (owner[static_cast<std::size_t>(id)] >= 0) {
      fill = robotColour(owner[static_cast<std::size_t>(id)]);
    } else {
      fill = "white";
    }
    svg << "<rect x=\"" << c.col * cell << "\" y=\"" << c.row * cell << "\" width=\"" << cell << "\" height=\"" << cell
        << "\" fill=\"" << fill << "\"/>";
    if (holders[static_cast<std::size_t>(id)] > 1) {
      svg << "<rect x=\"" << c.col * cell << "\" y=\"" << c.row * cell << "\" width=\"" << cell << "\" height=\"" << cell
          << "\" fill=\"url(#overlap)\"/>";
    }
    svg << '\n';
  }
  svg << "</g>\n";
  for (std::size_t k = 0; k < r.routes.size(); ++k) {
    const auto& wps = r.routes[k].route.waypoints;
    if (wps.empty()) continue;
    svg << "<polygon fill=\"none\" stroke=\"#202020\" stroke-opacity=\"0.55\" stroke-width=\"" << std::max(0.6, mini / 6.0)
        << "\" stroke-linejoin=\"round\" points=\"";
    for (const auto& w : wps) svg << (w.col + 0.5) * mini << ',' << (w.row + 0.5) * mini << ' ';
    svg << "\"/>\n";
  }
  for (std::size_t k = 0; k < r.starts.size(); ++k) {
    const map::Cell s = g.cell(r.starts[k]);
    const double cx = (s.col + 0.5) * cell;
    const double cy = (s.row + 0.5) * cell;
    svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << std::max(3.0, cell * 0.45)
        << "\" fill=\"black\"/><text x=\"" << cx << "\" y=\"" << cy + std::max(3.0, cell * 0.45) * 0.4
        << "\" font-size=\"" << std::max(5.0, cell * 0.6) << "\" fill=\"white\" text-anchor=\"middle\">"
        << (k < r.robot_ids.size() ? r.robot_ids[k] : static_cast<int>(k)) << "</text>\n";
  }
  svg << "</g>\n</svg>\n";
  return svg.str();
}

}  // namespace dodge::io
