// Grouped bar charts of a suite's summary: one group per team size, one bar per planner, in the
// robot palette of the plan pictures so a planner keeps its colour across charts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <vector>

#include "dodge/bench/suite.hpp"
#include "dodge/core/error.hpp"
#include "dodge/io/plan_svg.hpp"

namespace dodge::bench {
namespace {

struct Axis {
  double lo, hi;
  bool log;
  double map(double v, double top, double bottom) const {
    const double a = log ? std::log10(std::max(v, lo)) : v;
    const double l = log ? std::log10(lo) : lo, h = log ? std::log10(hi) : hi;
    return bottom - (a - l) / (h - l) * (bottom - top);
  }
};

double value(const Summary& s, Measure m) {
  switch (m) {
    case Measure::kRatio: return s.ratio_mean;
    case Measure::kOverlap: return 100.0 * s.overlap_mean;
    case Measure::kPlanSeconds: return s.seconds_median;
    case Measure::kTeamReward: return s.team_reward_mean ? -*s.team_reward_mean : 0.0;
  }
  return 0.0;
}

const char* title(Measure m) {
  switch (m) {
    case Measure::kRatio: return "ratio (max / ideal max), mean: lower is better, 1 is perfect balance";
    case Measure::kOverlap: return "overlap rate (% of coverable cells), mean: lower is better";
    case Measure::kPlanSeconds: return "plan time (s), median, log axis";
    case Measure::kTeamReward: return "team penalty -R_m (uncovered + overlap cells), mean: 0 is optimal";
  }
  return "";
}

double niceCeil(double v) {
  if (v <= 0) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double step : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (step * p >= v) return step * p;
  }
  return 10.0 * p;
}

std::string num(double v) {
  char buf[32];
  if (v == 0) return "0";  // never "-0"
  if (std::fabs(v) >= 1000 && std::fabs(v) < 1e7) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else if (std::fabs(v) < 0.01 || std::fabs(v) >= 1e7) {
    std::snprintf(buf, sizeof buf, "%.0e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

// The bar chart's frame in pixels: plot area from left to width - right and top to bottom,
// the legend in the right margin.
struct BarFrame {
  double width = 760, height = 380, left = 64, right = 150, top = 40, bottom = 330;
};

// The value axis: from 0 (ratios from 1) to a round number above the largest bar; plan times on a
// log axis of whole decades.
Axis valueAxis(const std::vector<Summary>& summary, Measure measure) {
  double hi = 0, lo = 1e300;
  for (const Summary& s : summary) {
    hi = std::max(hi, value(s, measure));
    if (value(s, measure) > 0) lo = std::min(lo, value(s, measure));
  }
  Axis axis{0.0, niceCeil(hi * 1.05), false};
  if (measure == Measure::kRatio) {
    axis.lo = 1.0;
    axis.hi = std::max(1.1, 1.0 + niceCeil((hi - 1.0) * 1.05));
  }
  if (measure == Measure::kPlanSeconds) {
    axis.log = true;
    const double smallest = lo < 1e300 ? lo : 1e-3;  // no positive time at all: start at 1 ms
    axis.lo = std::pow(10.0, std::floor(std::log10(smallest)));
    axis.hi = std::pow(10.0, std::ceil(std::log10(std::max(hi, axis.lo * 10))));
  }
  return axis;
}

// Grid lines and tick labels.
void drawTicks(std::ostream& svg, const BarFrame& f, const Axis& axis) {
  std::vector<double> ticks;
  if (axis.log) {
    for (double t = axis.lo; t <= axis.hi * 1.0001; t *= 10) ticks.push_back(t);
  } else {
    for (int i = 0; i <= 5; ++i) ticks.push_back(axis.lo + (axis.hi - axis.lo) * i / 5.0);
  }
  for (double t : ticks) {
    const double y = axis.map(t, f.top, f.bottom);
    svg << "<line x1=\"" << f.left << "\" y1=\"" << y << "\" x2=\"" << f.width - f.right << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << f.left - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << num(t) << "</text>\n";
  }
}

// One group of bars per team size, labelled below, each bar with its value on top.
void drawBars(std::ostream& svg, const BarFrame& f, const Axis& axis, const SuiteSpec& spec, const std::vector<Summary>& summary,
              Measure measure) {
  const int groups = static_cast<int>(spec.robots.size());
  const int bars = static_cast<int>(spec.entries.size());
  const double group_w = (f.width - f.right - f.left) / std::max(1, groups);
  const double bar_w = group_w * 0.8 / std::max(1, bars);
  for (int g = 0; g < groups; ++g) {
    const double gx = f.left + g * group_w + group_w * 0.1;
    svg << "<text x=\"" << gx + group_w * 0.4 << "\" y=\"" << f.bottom + 18 << "\" text-anchor=\"middle\">" << spec.robots[static_cast<std::size_t>(g)]
        << " robots</text>\n";
    for (const Summary& s : summary) {
      if (s.robots != spec.robots[static_cast<std::size_t>(g)]) continue;
      const double v = value(s, measure);
      const double x = gx + s.entry * bar_w;
      const double y = axis.map(v, f.top, f.bottom);
      svg << "<rect x=\"" << x << "\" y=\"" << std::min(y, f.bottom) << "\" width=\"" << bar_w * 0.9 << "\" height=\""
          << std::max(0.0, f.bottom - y) << "\" fill=\"" << io::robotColour(s.entry) << "\" stroke=\"#555\" stroke-width=\"0.5\"/>\n"
          << "<text x=\"" << x + bar_w * 0.45 << "\" y=\"" << std::min(y, f.bottom) - 3 << "\" text-anchor=\"middle\" font-size=\"9\">"
          << num(v) << "</text>\n";
    }
  }
}

void drawLegend(std::ostream& svg, const BarFrame& f, const SuiteSpec& spec) {
  const int bars = static_cast<int>(spec.entries.size());
  for (int e = 0; e < bars; ++e) {
    const double y = f.top + 10 + e * 20;
    svg << "<rect x=\"" << f.width - f.right + 16 << "\" y=\"" << y - 10 << "\" width=\"14\" height=\"14\" fill=\"" << io::robotColour(e)
        << "\" stroke=\"#555\" stroke-width=\"0.5\"/>\n<text x=\"" << f.width - f.right + 36 << "\" y=\"" << y + 2 << "\">"
        << spec.entries[static_cast<std::size_t>(e)].label << "</text>\n";
  }
}

}  // namespace

std::string barChartSvg(const SuiteResult& result, const std::vector<Summary>& summary, Measure measure) {
  const SuiteSpec& spec = result.spec;
  const BarFrame f;
  const Axis axis = valueAxis(summary, measure);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.width << "\" height=\"" << f.height << "\" viewBox=\"0 0 "
      << f.width << ' ' << f.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << f.left << "\" y=\"20\" font-size=\"14\">" << spec.name << ", " << spec.rows << "x" << spec.cols << " cells, "
      << spec.runs << " runs: " << title(measure) << "</text>\n";
  drawTicks(svg, f, axis);
  drawBars(svg, f, axis, spec, summary, measure);
  svg << "<line x1=\"" << f.left << "\" y1=\"" << f.bottom << "\" x2=\"" << f.width - f.right << "\" y2=\"" << f.bottom << "\" stroke=\"#333\"/>\n";
  drawLegend(svg, f, spec);
  svg << "</svg>\n";
  return svg.str();
}

std::string learningCurvesSvg(const std::vector<Curve>& curves) {
  struct Series {
    std::vector<double> x, y;
  };
  std::vector<Series> series;
  double xmax = 1, ymin = -1;
  for (const Curve& c : curves) {
    std::ifstream in(c.csv);
    if (!in) throw InputError(c.csv + ": cannot read the learning curve of '" + c.label + "'");
    Series s;
    std::string line;
    std::getline(in, line);  // header
    for (int number = 2; std::getline(in, line); ++number) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
      char* end1 = nullptr;
      char* end4 = nullptr;
      const double x = cells.size() > 4 ? std::strtod(cells[1].c_str(), &end1) : 0.0;
      const double y = cells.size() > 4 ? std::strtod(cells[4].c_str(), &end4) : 0.0;
      if (cells.size() < 5 || end1 == cells[1].c_str() || end4 == cells[4].c_str()) {
        throw InputError(c.csv + ":" + std::to_string(number) + ": expected update,episodes,robots,mean_reward,baseline,..., found '" +
                         line + "'");
      }
      s.x.push_back(x);
      s.y.push_back(y);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
    }
    series.push_back(std::move(s));
  }
  const double width = 800, height = 400, left = 64, right = 130, top = 36, bottom = 360;
  const double ylo = -niceCeil(-ymin);
  const auto px = [&](double v) { return left + (width - left - right) * v / xmax; };
  const auto py = [&](double v) { return top + (bottom - top) * (v / ylo); };
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" font-family=\"sans-serif\" "
      << "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" << left
      << "\" y=\"20\" font-size=\"14\">team reward R_m (EMA baseline) against training episodes: 0 is optimal</text>\n";
  for (int k = 0; k <= 5; ++k) {
    const double v = ylo * k / 5.0, e = xmax * k / 5.0;
    svg << "<line x1=\"" << left << "\" x2=\"" << width - right << "\" y1=\"" << py(v) << "\" y2=\"" << py(v) << "\" stroke=\"#ddd\"/>"
        << "<text x=\"" << left - 6 << "\" y=\"" << py(v) + 4 << "\" text-anchor=\"end\">" << num(v) << "</text>\n"
        << "<text x=\"" << px(e) << "\" y=\"" << bottom + 16 << "\" text-anchor=\"middle\">" << num(std::round(e)) << "</text>\n";
  }
  svg << "<text x=\"" << (left + width - right) / 2 << "\" y=\"" << height - 6 << "\" text-anchor=\"middle\">episodes</text>\n";
  static constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
  for (std::size_t i = 0; i < series.size(); ++i) {
    const char* colour = kColours[i % std::size(kColours)];
    svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.6\" points=\"";
    for (std::size_t j = 0; j < series[i].x.size(); ++j) svg << px(series[i].x[j]) << ',' << py(series[i].y[j]) << ' ';
    svg << "\"/>\n<line x1=\"" << width - right + 14 << "\" x2=\"" << width - right + 34 << "\" y1=\"" << top + 10 + 20 * i
        << "\" y2=\"" << top + 10 + 20 * i << "\" stroke=\"" << colour << "\" stroke-width=\"3\"/><text x=\"" << width - right + 40
        << "\" y=\"" << top + 14 + 20 * i << "\">" << curves[i].label << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace dodge::bench
