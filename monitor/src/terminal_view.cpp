#include "dodge/monitor/terminal_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dodge/io/plan_svg.hpp"

namespace dodge::monitor {
namespace {

struct Rgb {
  unsigned r = 0;
  unsigned g = 0;
  unsigned b = 0;
};

// io::robotColour gives "#rrggbb" for the first 20 robots and "hsl(h,s%,l%)" after.
Rgb parseColour(const std::string& css) {
  Rgb c;
  if (std::sscanf(css.c_str(), "#%2x%2x%2x", &c.r, &c.g, &c.b) == 3) return c;
  double h = 0.0;
  double s = 0.0;
  double l = 0.0;
  if (std::sscanf(css.c_str(), "hsl(%lf,%lf%%,%lf%%)", &h, &s, &l) != 3) return {200, 200, 200};
  s /= 100.0;
  l /= 100.0;
  const double chroma = (1.0 - std::fabs(2.0 * l - 1.0)) * s;
  const double x = chroma * (1.0 - std::fabs(std::fmod(h / 60.0, 2.0) - 1.0));
  const double m = l - chroma / 2.0;
  const int sector = static_cast<int>(h / 60.0) % 6;
  const double rgb[6][3] = {{chroma, x, 0}, {x, chroma, 0}, {0, chroma, x}, {0, x, chroma}, {x, 0, chroma}, {chroma, 0, x}};
  const auto channel = [&](int i) { return static_cast<unsigned>(std::lround(255.0 * (rgb[sector][i] + m))); };
  return {channel(0), channel(1), channel(2)};
}

std::string rgbCode(const Rgb& c) {
  return std::to_string(c.r) + ";" + std::to_string(c.g) + ";" + std::to_string(c.b);
}

// One character of the map: its SGR parameters (empty: default colours) and its text.
struct Glyph {
  std::string sgr;
  std::string text;
};

// Each robot's colour, in mission order.
std::vector<Rgb> robotColours(const FleetView& view) {
  std::vector<Rgb> colours;
  for (std::size_t k = 0; k < view.robots().size(); ++k) colours.push_back(parseColour(io::robotColour(static_cast<int>(k))));
  return colours;
}

// The robot index that holds each cell first (mission order), -1 where none does.
std::vector<int> cellOwners(const FleetView& view) {
  std::vector<int> owner(static_cast<std::size_t>(view.mission().grid.size()), -1);
  for (std::size_t k = 0; k < view.robots().size(); ++k) {
    for (const std::int32_t c : view.robots()[k].plan.subarea_cells) {
      if (owner[static_cast<std::size_t>(c)] < 0) owner[static_cast<std::size_t>(c)] = static_cast<int>(k);
    }
  }
  return owner;
}

bool cellDriven(const FleetView& view, map::Cell c) {
  for (int dr = 0; dr < 2; ++dr) {
    for (int dc = 0; dc < 2; ++dc) {
      if (view.driveCount(map::MiniCell{2 * c.row + dr, 2 * c.col + dc}) == 0) return false;
    }
  }
  return true;
}

// Where each robot is drawn: its current mini-cell's cell, or its start before any progress.
std::vector<int> robotAt(const FleetView& view) {
  const map::CellGrid& grid = view.mission().grid;
  std::vector<int> at(static_cast<std::size_t>(grid.size()), -1);
  for (std::size_t k = 0; k < view.robots().size(); ++k) {
    const RobotView& r = view.robots()[k];
    const map::Cell c = r.covered > 0 ? map::Cell{r.current.row / 2, r.current.col / 2} : r.start;
    at[static_cast<std::size_t>(grid.id(c))] = static_cast<int>(k);
  }
  return at;
}

Glyph robotGlyph(const FleetView& view, int k, const std::vector<Rgb>& colours, Clock::time_point now,
                 const TerminalStyle& style) {
  const RobotView& r = view.robots()[static_cast<std::size_t>(k)];
  const std::string id(1, baseThirtySix(r.id));
  if (!style.colour) return {"", id};
  if (r.heard && !view.alive(r, now)) return {"1;97;41", id};  // dead: white on red
  return {"1;38;2;0;0;0;48;2;" + rgbCode(colours[static_cast<std::size_t>(k)]), id};
}

Glyph cellGlyph(const FleetView& view, map::CellId id, int owner, const std::vector<Rgb>& colours,
                const TerminalStyle& style) {
  const map::CellGrid& grid = view.mission().grid;
  if (grid.blocked(id)) return {style.colour ? "38;5;240" : "", "#"};
  if (owner < 0) return {"", "."};
  const bool driven = cellDriven(view, grid.cell(id));
  if (!style.colour) return {"", driven ? "+" : ":"};
  const std::string rgb = rgbCode(colours[static_cast<std::size_t>(owner)]);
  if (driven) return {"48;2;" + rgb, " "};
  return {"38;2;" + rgb, "\xc2\xb7"};  // a middle dot in the robot's colour
}

// The map's lines, each ending in a reset and clear-to-end-of-line.
std::string renderMap(const FleetView& view, Clock::time_point now, const TerminalStyle& style) {
  const map::CellGrid& grid = view.mission().grid;
  const std::vector<Rgb> colours = robotColours(view);
  const std::vector<int> owner = cellOwners(view);
  const std::vector<int> at = robotAt(view);
  std::string out;
  for (int row = 0; row < grid.rows(); ++row) {
    std::string sgr;
    for (int col = 0; col < grid.cols(); ++col) {
      const map::CellId id = grid.id(map::Cell{row, col});
      const auto i = static_cast<std::size_t>(id);
      const Glyph g = at[i] >= 0 ? robotGlyph(view, at[i], colours, now, style)
                                 : cellGlyph(view, id, owner[i], colours, style);
      if (g.sgr != sgr) out += "\x1b[0" + (g.sgr.empty() ? std::string() : ";" + g.sgr) + "m";
      sgr = g.sgr;
      out += g.text;
    }
    out += (sgr.empty() ? "" : "\x1b[0m") + std::string("\x1b[K\n");
  }
  return out;
}

std::string format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// Rounded down to 0.1%, so that 100.0% means complete.
std::string percent(double fraction) { return format("%.1f%%", std::floor(fraction * 1000.0) / 10.0); }

double elapsedSeconds(const FleetView& view, Clock::time_point now) {
  const auto first = view.firstAccepted();
  return first ? std::chrono::duration<double>(now - *first).count() : 0.0;
}

std::string header(const FleetView& view, Clock::time_point now) {
  return view.mission().source + "  epoch " + std::to_string(view.epoch()) + "  coverage " +
         percent(view.coverageFraction()) + "  overlap " + std::to_string(view.overlap()) + "  ratio " +
         format("%.2f", view.ratio()) + "  replicas agree " + (view.replicasAgree() ? "yes" : "no") + "  elapsed " +
         format("%.1f s", elapsedSeconds(view, now));
}

// Disagreement is only claimed once every robot has planned.
std::string replicasWord(const FleetView& view) {
  if (view.replicasAgree()) return "replicas agree";
  return view.plannedCount() < static_cast<int>(view.robots().size()) ? "replicas pending" : "replicas differ";
}

std::string liveness(const FleetView& view, const RobotView& r, Clock::time_point now) {
  if (!r.heard) return "unheard";
  return view.alive(r, now) ? "alive" : "dead";
}

std::string robotLine(const FleetView& view, std::size_t k, Clock::time_point now, const TerminalStyle& style) {
  const RobotView& r = view.robots()[k];
  std::string line = style.colour ? "\x1b[48;2;" + rgbCode(parseColour(io::robotColour(static_cast<int>(k)))) + "m  \x1b[0m "
                                  : std::string();
  const std::string state = r.heard ? std::string(stateName(r.state)) : "-";  // the last one it sent
  line += format("robot %2d  %-7s  %-9s  ", r.id, liveness(view, r, now).c_str(), state.c_str());
  if (r.has_plan) {
    line += format("cells %4zu  ", r.plan.subarea_cells.size()) + progressBar(r.covered, r.plan.route.size());
  } else {
    line += "no plan";
  }
  if (r.restarts > 0) line += "  restarts " + std::to_string(r.restarts);
  return line;
}

std::string footer(const FleetView& view) {
  std::string line = "rejected " + view.rejections().summary();
  line += "  restarts " + std::to_string(view.restarts());
  if (view.complete()) line += "  complete";
  if (view.allFinished()) line += "  all finished";
  return line;
}

}  // namespace

char baseThirtySix(int id) {
  if (id < 0 || id >= 36) return '?';
  return static_cast<char>(id < 10 ? '0' + id : 'a' + (id - 10));
}

std::string progressBar(std::uint64_t covered, std::uint64_t length, int width) {
  const std::uint64_t done = length > 0 ? std::min(covered, length) : 0;
  const auto w = static_cast<std::uint64_t>(std::max(0, width));
  const std::uint64_t filled = length > 0 ? done * w / length : 0;
  const std::uint64_t pct = length > 0 ? done * 100 / length : 0;
  return "[" + std::string(filled, '#') + std::string(w - filled, '.') + "] " + format("%3u%%", static_cast<unsigned>(pct));
}

std::string renderFrame(const FleetView& view, Clock::time_point now, const TerminalStyle& style) {
  const map::CellGrid& grid = view.mission().grid;
  const auto robots = static_cast<int>(view.robots().size());
  const bool map_fits = grid.cols() <= style.columns && grid.rows() <= style.rows - robots - 4;
  const std::string eol = "\x1b[K\n";  // clear what the previous frame left on the line
  std::string out = "\x1b[H";
  out += header(view, now) + eol + eol;
  if (map_fits) out += renderMap(view, now, style) + eol;
  for (std::size_t k = 0; k < view.robots().size(); ++k) out += robotLine(view, k, now, style) + eol;
  out += footer(view) + "\x1b[K\x1b[J";
  return out;
}

std::string statusLine(const FleetView& view, Clock::time_point now) {
  const auto robots = view.robots().size();
  std::string line = "coverage " + percent(view.coverageFraction()) + "  robots " + std::to_string(view.aliveCount(now)) +
                     "/" + std::to_string(robots) + " alive  planned " + std::to_string(view.plannedCount()) + "/" +
                     std::to_string(robots) + "  overlap " + std::to_string(view.overlap()) + "  ratio " +
                     format("%.2f", view.ratio()) + "  " + replicasWord(view);
  if (view.complete()) line += "  complete";
  if (view.rejectedTotal() > 0) line += "  rejected " + std::to_string(view.rejectedTotal());
  return line;
}

}  // namespace dodge::monitor
